"""The virtual board's host checkers (check_frames.py, check_kms_state.py) share this: each
check prints one line, and the failed ones are kept for the verdict."""


class Checklist:
    def __init__(self):
        self.fails = []

    def __call__(self, ok, what):
        print(f"vboard check: {'ok  ' if ok else 'FAIL'} {what}")
        if not ok:
            self.fails.append(what)
