#include "graphone_aligner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace talkface::lts_train {
namespace {

struct Shape {
  int letters, phones;
};

std::vector<Shape> shapes(const AlignerOptions& o) {
  std::vector<Shape> s{{1, 0}, {1, 1}, {1, 2}, {2, 0}, {2, 1}};
  if (o.allow_two_two) s.push_back({2, 2});
  return s;
}

std::uint32_t chunk_key(const TrainingPair& p, int i, int j, Shape s) {
  Graphone g;
  g.letter1 = (*p.letters)[i];
  if (s.letters == 2) g.letter2 = (*p.letters)[i + 1];
  if (s.phones >= 1) g.phone1 = (*p.phones)[j];
  if (s.phones == 2) g.phone2 = (*p.phones)[j + 1];
  return g.key();
}

// Forward-backward of one pair; adds its expected chunk counts to `counts`. Returns log Z or
// NaN when the pair has no alignment.
double expect(const TrainingPair& p, const std::vector<Shape>& sh, const std::vector<double>& prob,
              std::vector<double>& counts, std::vector<double>& alpha, std::vector<double>& beta) {
  const int L = static_cast<int>(p.letters->size()), M = static_cast<int>(p.phones->size());
  const int W = M + 1;
  alpha.assign(static_cast<std::size_t>((L + 1) * W), 0.0);
  beta.assign(alpha.size(), 0.0);
  alpha[0] = 1.0;
  for (int i = 0; i < L; ++i)
    for (int j = 0; j <= M; ++j) {
      double a = alpha[i * W + j];
      if (a == 0.0) continue;
      for (Shape s : sh)
        if (i + s.letters <= L && j + s.phones <= M)
          alpha[(i + s.letters) * W + j + s.phones] += a * prob[chunk_key(p, i, j, s)];
    }
  double z = alpha[L * W + M];
  if (!(z > 0.0)) return std::nan("");
  beta[L * W + M] = 1.0;
  for (int i = L - 1; i >= 0; --i)
    for (int j = M; j >= 0; --j) {
      double b = 0.0;
      for (Shape s : sh)
        if (i + s.letters <= L && j + s.phones <= M) {
          std::uint32_t k = chunk_key(p, i, j, s);
          double t = prob[k] * beta[(i + s.letters) * W + j + s.phones];
          b += t;
          if (t > 0.0 && alpha[i * W + j] > 0.0) counts[k] += alpha[i * W + j] * t / z;
        }
      beta[i * W + j] = b;
    }
  return std::log(z);
}

std::vector<std::uint32_t> viterbi(const TrainingPair& p, const std::vector<Shape>& sh,
                                   const std::vector<double>& logp) {
  const int L = static_cast<int>(p.letters->size()), M = static_cast<int>(p.phones->size());
  const int W = M + 1;
  std::vector<double> best(static_cast<std::size_t>((L + 1) * W), -INFINITY);
  std::vector<int> from(best.size(), -1);
  best[0] = 0.0;
  for (int i = 0; i < L; ++i)
    for (int j = 0; j <= M; ++j) {
      double b = best[i * W + j];
      if (b == -INFINITY) continue;
      for (std::size_t si = 0; si < sh.size(); ++si) {
        Shape s = sh[si];
        if (i + s.letters > L || j + s.phones > M) continue;
        double v = b + logp[chunk_key(p, i, j, s)];
        int to = (i + s.letters) * W + j + s.phones;
        if (v > best[to]) {
          best[to] = v;
          from[to] = static_cast<int>(si);
        }
      }
    }
  std::vector<std::uint32_t> keys;
  if (best[L * W + M] == -INFINITY) return keys;
  int i = L, j = M;
  while (i > 0 || j > 0) {
    Shape s = sh[from[i * W + j]];
    i -= s.letters;
    j -= s.phones;
    keys.push_back(chunk_key(p, i, j, s));
  }
  std::reverse(keys.begin(), keys.end());
  return keys;
}

}  // namespace

Graphone Graphone::from_key(std::uint32_t k) {
  Graphone g;
  g.phone2 = static_cast<std::uint8_t>(k % 40);
  k /= 40;
  g.phone1 = static_cast<std::uint8_t>(k % 40);
  k /= 40;
  g.letter2 = static_cast<std::uint8_t>(k % 28);
  g.letter1 = static_cast<std::uint8_t>(k / 28);
  return g;
}

std::vector<std::vector<std::uint32_t>> align(const std::vector<TrainingPair>& pairs,
                                              const AlignerOptions& options) {
  const auto sh = shapes(options);
  // Uniform start: every chunk shape that occurs is equally likely.
  std::vector<double> prob(kGraphoneKeys, 1.0);
  const int threads = std::max(1, options.threads);
  std::vector<std::vector<double>> counts(threads, std::vector<double>(kGraphoneKeys));
  for (int it = 0; it < options.iterations; ++it) {
    std::vector<double> loglik(threads, 0.0);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        std::fill(counts[t].begin(), counts[t].end(), 0.0);
        std::vector<double> alpha, beta;
        for (std::size_t i = t; i < pairs.size(); i += threads) {
          double l = expect(pairs[i], sh, prob, counts[t], alpha, beta);
          if (!std::isnan(l)) loglik[t] += l;
        }
      });
    for (auto& th : pool) th.join();
    double total = 0.0;
    for (std::uint32_t k = 0; k < kGraphoneKeys; ++k) {
      double c = 0.0;
      for (int t = 0; t < threads; ++t) c += counts[t][k];
      Graphone g = Graphone::from_key(k);
      if (g.letter2 != 0 || g.phone2 != 0) c *= options.multi_penalty;
      prob[k] = c;
      total += c;
    }
    for (double& p : prob) p /= total;
    double ll = 0.0;
    for (double l : loglik) ll += l;
    std::fprintf(stderr, "lts_train: EM iteration %d, log-likelihood %.1f\n", it + 1, ll);
  }
  std::vector<double> logp(kGraphoneKeys);
  for (std::uint32_t k = 0; k < kGraphoneKeys; ++k) logp[k] = prob[k] > 0 ? std::log(prob[k]) : -INFINITY;
  std::vector<std::vector<std::uint32_t>> out(pairs.size());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t i = t; i < pairs.size(); i += threads) out[i] = viterbi(pairs[i], sh, logp);
    });
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace talkface::lts_train
