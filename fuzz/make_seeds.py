#!/usr/bin/env python3
"""Writes the small seed corpora under fuzz/corpus/<target>/ (committed; re-run to remake them).

The lexicon and LTS seeds are made by the project's own tools from a 41-line extract of CMUdict,
when a release build is given: make_seeds.py [BUILD_DIR] (default build/release)."""
import json, os, struct, subprocess, sys, tempfile, zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
BUILD = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "release")
CMUDICT = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict"


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


# text_phonemize: the first byte picks the cut-off (max_chars = 4 * byte + 1).
for i, t in enumerate(["\xffHello, world. Don't stop!", "\x40Dr. Smith paid $5 for 21st-century NASA tech, XYZ!",
                       "\xffI'm at 10% of 1,999 o'clock... 3.14 1000000000000000000000",
                       "\x10caf\u00e9 na\u00efve \U0001F600 \x00\x07 \u2019tis", "\xff?!... ,,; zorgle blorptastic",
                       "\xffCall 555-0123 or +1 (800) 555-0199. It's 72\u00b0F, -5 \u00b0C. Henry VIII's GPUs, "
                       "World War II, 2023-2024, 3-4 people, CEO's MIX."]):
    put("text_phonemize", f"seed{i}", t.encode("utf-8", "surrogatepass"))

# control_line: the first byte picks where the input is cut in two (as a socket's reads split).
for i, t in enumerate(['\x05{"cmd":"hello","id":1}\n{"cmd":"say","text":"Hello there.","interrupt":true}\n',
                       '\x20{"cmd":"append","utterance":"a","text":"The first"}\r\n{"cmd":"append","utterance":7,"final":true}\n',
                       '\x00{"cmd":"set","wpm":200,"captions":false,"volume":0.5,"voice":"kal"}\n{"cmd":"stop","clear_queue":false}\n',
                       '\x40{"cmd":"subscribe","viseme":true}\n{"cmd":"status","id":"s"}\n{"cmd":"say",\n[1,2]\n{"cmd":5}\n',
                       '\x10{"cmd":"say","text":"' + "x" * 600 + '"}\n' + "y" * 5000 + '\n{"cmd":"bogus"}\n']):
    put("control_line", f"seed{i}", t)

# config: the shipped config file and a few settings.
put("config", "talkface.conf", open(os.path.join(ROOT, "packaging", "talkface.conf")).read())
put("config", "headless", "[display]\nbackend = headless\nfit = fill\n[input]\nsources = hid,gpio,stdin\n")
put("config", "speech", "[speech]\nwpm = 200\nmax_chars = 50\nqueue = 2\n[idle]\nblink = false\nblink_min_s = 3\n")
put("config", "gpio", "[gpio]\nchip = gpiochip1\nline = 5\nactive_low = false\nshort_press = say\nlong_press = none\n")

# input_script
put("input_script", "typing", "pace 0.05\n0.5 type hello world\n1.8 key enter\n2.0 button short\n9.0 end\n")
put("input_script", "unplug", "0 type ab\n0.5 unplug\n0.6 plug\n0.7 key backspace\n1 button long\n")
put("input_script", "utf8", "# umlauts\n0.1 type gr\u00fc\u00dfe \u20ac5\n0.2 key left\n0.3 key home\n")

# hid_report: [descriptor length][descriptor][reports separated by FF FE]
BOOT = bytes([0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00, 0x25, 0x01,
              0x75, 0x01, 0x95, 0x08, 0x81, 0x02, 0x95, 0x01, 0x75, 0x08, 0x81, 0x01, 0x95, 0x05, 0x75, 0x01,
              0x05, 0x08, 0x19, 0x01, 0x29, 0x05, 0x91, 0x02, 0x95, 0x01, 0x75, 0x03, 0x91, 0x01, 0x95, 0x06,
              0x75, 0x08, 0x15, 0x00, 0x25, 0x65, 0x05, 0x07, 0x19, 0x00, 0x29, 0x65, 0x81, 0x00, 0xC0])
MEDIA = bytes([0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x85, 0x01, 0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00,
               0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02, 0x95, 0x01, 0x75, 0x08, 0x81, 0x03, 0x95, 0x05,
               0x75, 0x01, 0x05, 0x08, 0x19, 0x01, 0x29, 0x05, 0x91, 0x02, 0x95, 0x01, 0x75, 0x03, 0x91, 0x03,
               0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x26, 0xFF, 0x00, 0x05, 0x07, 0x19, 0x00, 0x2A, 0xFF, 0x00,
               0x81, 0x00, 0xC0, 0x05, 0x0C, 0x09, 0x01, 0xA1, 0x01, 0x85, 0x02, 0x15, 0x00, 0x26, 0x3C, 0x02,
               0x19, 0x00, 0x2A, 0x3C, 0x02, 0x75, 0x10, 0x95, 0x01, 0x81, 0x00, 0xC0, 0x05, 0x01, 0x09, 0x80,
               0xA1, 0x01, 0x85, 0x03, 0x19, 0x81, 0x29, 0x83, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x03,
               0x81, 0x02, 0x95, 0x05, 0x81, 0x01, 0xC0])
NKRO = bytes([0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x85, 0x04, 0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00,
              0x25, 0x01, 0x95, 0x08, 0x75, 0x01, 0x81, 0x02, 0x95, 0x01, 0x75, 0x08, 0x81, 0x01, 0x05, 0x07,
              0x19, 0x00, 0x29, 0x7F, 0x15, 0x00, 0x25, 0x01, 0x95, 0x80, 0x75, 0x01, 0x81, 0x02, 0xC0])
SEP = b"\xff\xfe"
boot_reports = [bytes([0, 0, 0x0B, 0, 0, 0, 0, 0]), bytes([2, 0, 0x0B, 0x0C, 0, 0, 0, 0]), bytes([0] * 8),
                bytes([0, 0, 1, 1, 1, 1, 1, 1])]
put("hid_report", "boot", bytes([len(BOOT)]) + BOOT + SEP.join(boot_reports))
put("hid_report", "media", bytes([len(MEDIA)]) + MEDIA + SEP.join(
    [bytes([1, 0, 0, 0x04, 0, 0, 0, 0, 0]), bytes([2, 0xE9, 0x00]), bytes([3, 1]), bytes([1] + [0] * 8)]))
put("hid_report", "nkro", bytes([len(NKRO)]) + NKRO + SEP.join(
    [bytes([4, 2, 0] + [0xF0] + [0] * 15), bytes([4, 0, 0] + [0] * 16)]))

# labelme: a LabelMe 5 file of the 17 points, and odd shapes.
LABELS = ["mouth_left", "mouth_right", "upper_lip_top", "upper_lip_bottom", "lower_lip_top", "lower_lip_bottom",
          "lower_lip_left", "lower_lip_right", "forehead", "temple_right", "cheek_right", "jaw_right", "chin",
          "jaw_left", "cheek_left", "temple_left", "nose_tip"]
POINTS = [[25.75, 44.5], [38.25, 44.5], [32.0, 43.47], [32.0, 44.38], [32.0, 44.56], [32.0, 45.94], [28.88, 45.76],
          [35.12, 45.76], [32.0, 14.5], [43.45, 25.62], [45.24, 37.5], [42.49, 47.75], [32.0, 53.5], [21.51, 47.75],
          [18.76, 37.5], [20.55, 25.62], [32.0, 38.0]]
shapes = [{"label": l, "points": [p], "shape_type": "point", "group_id": None, "flags": {}} for l, p in zip(LABELS, POINTS)]
lm = {"version": "5.2.1", "flags": {}, "shapes": shapes, "imagePath": "k.png", "imageData": None,
      "imageHeight": 64, "imageWidth": 64}
put("labelme", "points", json.dumps(lm))
put("labelme", "polygon", json.dumps({"shapes": [{"label": "chin", "points": [[1, 2], [3, 4]], "shape_type": "polygon"},
                                                {"label": "x", "points": [[1e308, -0.0]], "shape_type": "point"}]}))
put("labelme", "dup", '{"shapes": [], "shapes": [], "imageWidth": -1}')

# face_manifest: faces over the fuzzer's folder (k.png 64x64, j.jpg, s.png 32x32, k.json, bad.png).
VISEMES = ["CH", "K", "T", "P", "F", "TH", "W", "HH", "Y", "NG", "EH", "EY", "ER", "UH", "AA", "AO", "AW", "AY",
           "UW", "OW", "OY", "IY", "IH", "AE", "AH", "CM"]
inline = {l: p for l, p in zip(LABELS, POINTS)}
keys = {v: {"image": "k.png", "points": inline} for v in VISEMES}
put("face_manifest", "inline", json.dumps({"schema_version": 1, "name": "fuzz", "grid": {"face_cols": 3, "face_rows": 4,
                                           "mouth_cols": 14, "mouth_rows": 13, "mouth_margin": 0.06}, "keys": keys}))
keys2 = {v: {"image": "k.png"} for v in VISEMES}  # LabelMe k.json beside k.png
keys2["AA"] = {"image": "j.jpg", "labelme": "k.json"}
keys2["blink"] = {"image": "k.png", "labelme": "k.json"}
put("face_manifest", "labelme", json.dumps({"schema_version": 1, "keys": keys2}))
keys3 = dict(keys)
keys3["P"] = {"image": "s.png", "points": inline}
keys3["T"] = {"image": "bad.png", "points": inline}
keys3["K"] = {"image": "none.png", "points": {"chin": [1, 2], "nose": [3]}}
put("face_manifest", "errors", json.dumps({"schema_version": 1, "grid": {"face_cols": 0}, "keys": keys3}))

# image_decode: tiny PNGs (RGBA, grey, palette, 16-bit) made here; tiny.jpg (64x64, quality 80) is the j.jpg
# that face_manifest_fuzz writes into its folder through the project's write_jpeg, copied once.
def png(w, h, color_type, depth, raw, plte=None):
    def chunk(t, b):
        return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b) & 0xFFFFFFFF)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0))
    if plte:
        out += chunk(b"PLTE", plte)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
put("image_decode", "rgba.png", png(4, 3, 6, 8, b"".join(b"\x00" + bytes(range(16)) for _ in range(3))))
put("image_decode", "grey.png", png(5, 2, 0, 8, b"".join(b"\x01" + bytes([10, 20, 30, 40, 50]) for _ in range(2))))
put("image_decode", "palette.png", png(3, 3, 3, 2, b"\x00\x1b" * 3, plte=b"\xff\x00\x00\x00\xff\x00\x00\x00\xff"))
put("image_decode", "rgb16.png", png(2, 2, 2, 16, b"".join(b"\x00" + bytes(12) for _ in range(2))))

with tempfile.TemporaryDirectory() as tmp:
    dict_path = os.path.join(tmp, "tiny.dict")
    words = {"cat", "dog", "hello", "world", "the", "a", "of", "talk", "face", "kiosk", "apple", "zebra", "quick",
             "brown", "fox", "jump", "over", "lazy", "don't", "xray"}
    with open(CMUDICT) as f, open(dict_path, "w") as out:
        for line in f:
            if line.split(" ", 1)[0].split("(")[0] in words:
                out.write(line)
    tools = os.path.join(BUILD, "tools")
    lex, lts = os.path.join(tools, "talkface-lexicon-compile"), os.path.join(tools, "lts_train", "talkface-lts-train")
    if os.path.exists(lex) and os.path.exists(lts):
        subprocess.run([lex, dict_path, os.path.join(tmp, "tiny.lex")], check=True, stdout=subprocess.DEVNULL)
        subprocess.run([lts, "--dict", dict_path, "--out", os.path.join(tmp, "tiny.lts"), "--order", "3",
                        "--iterations", "2", "--threads", "1"], check=True, stderr=subprocess.DEVNULL)
        put("lexicon", "tiny.lex", open(os.path.join(tmp, "tiny.lex"), "rb").read())
        put("lts", "tiny.lts", open(os.path.join(tmp, "tiny.lts"), "rb").read())
    else:
        print("no release build tools under", tools, "- lexicon/lts seeds not remade", file=sys.stderr)
put("lexicon", "header-only", b"TFLX" + struct.pack("<5I", 1, 0, 0, 0, 0) + struct.pack("<3I", 0, 0, 0))
put("lts", "magic-only", b"TFLTSMDL" + struct.pack("<I", 2))
