"""rail_utf8_nfc, with which meta-file names are compared (issue 26.15),
against Python's unicodedata: every code point that has a canonical
decomposition, decomposed (NFD, as macOS writes file names), composes
back to its NFC form; so do decomposed words of many scripts, marks
stacked in canonical order, Hangul syllables with and without a final
jamo, text already composed, and text that is not UTF-8 (left as it is).
The tables come from lib/core/nfc_table.py; its output must be the header in
the tree, or the tables and the Unicode of this Python differ."""
import os
import random
import subprocess
import sys
import unicodedata as ud

from railtest import BUILD, SRC, Tap

t = Tap()
helper = os.path.join(BUILD, "tests", "welch", "welch_helper")


def composed(lines):
    p = subprocess.run([helper, "nfc"], input="\n".join(lines).encode() +
                       b"\n", stdout=subprocess.PIPE, timeout=120)
    return p.returncode, p.stdout.decode("utf-8", "surrogateescape") \
        .split("\n")[:-1]


gen = subprocess.run([sys.executable, os.path.join(SRC, "lib", "core",
                                                   "nfc_table.py")],
                     stdout=subprocess.PIPE, timeout=300).stdout.decode()
with open(os.path.join(SRC, "lib", "core", "nfc_table.h")) as f:
    same = f.read() == gen
t.ok(same, "lib/core/nfc_table.h is what lib/core/nfc_table.py writes from Unicode %s"
     % ud.unidata_version)

# Every code point with a canonical decomposition (not surrogates).
chars = [chr(c) for c in range(0x110000) if not 0xd800 <= c < 0xe000 and
         ud.decomposition(chr(c)) and
         not ud.decomposition(chr(c)).startswith("<")]
chars += [chr(c) for c in range(0xac00, 0xd7a4, 7)]     # Hangul syllables
nfd = [ud.normalize("NFD", c) for c in chars]
st, out = composed(nfd)
want = [ud.normalize("NFC", c) for c in chars]
bad = [(c, o, w) for c, o, w in zip(chars, out, want) if o != w]
t.ok(st == 0 and len(out) == len(want) and not bad, "%d code points with a "
     "canonical decomposition: NFD composes to NFC" % len(chars), bad[:5])

# Words, stacked marks in canonical order, composed text as it is.
words = ["Br\u00fccke", "\u0150sz", "Vi\u1ec7t Nam \u1ea0\u1ef9",
         "\u1e69\u1e0b\u0323\u0307", "q\u0307\u0323", "\u0391\u0301\u0345",
         "\u1f85\u1fb3", "\u0439\u0451\u0457", "\u0915\u093c\u0929",
         "\ud55c\uad6d\uc5b4 \ucc44", "\u0b47\u0b3e\u0b48",
         "a\u0328\u0301\u0323", "e\u0302\u0323\u0301", "\u212b \u2126",
         "\u00c5\u030a", "x\u0301", "\u0301lead", "plain ASCII 123"]
rng = random.Random(9)
marks = [0x300, 0x301, 0x302, 0x303, 0x308, 0x30a, 0x30c, 0x323, 0x327,
         0x328, 0x331, 0x345]
for _ in range(2000):
    s = "".join(rng.choice("aeiouAEIOUcnszyw\u03b1\u03c9\u0438") +
                "".join(chr(rng.choice(marks)) for _ in range(rng.randint(
                    0, 3))) for _ in range(rng.randint(1, 6)))
    words.append(s)
inputs = [ud.normalize("NFD", w) for w in words] + \
    [ud.normalize("NFC", w) for w in words]
st, out = composed(inputs)
want = [ud.normalize("NFC", w) for w in words] * 2
bad = [(i, o, w) for i, o, w in zip(inputs, out, want) if o != w]
t.ok(st == 0 and len(out) == len(want) and not bad, "%d decomposed and "
     "composed words: NFC" % len(inputs), bad[:5])

# Not UTF-8: as it is.
p = subprocess.run([helper, "nfc"], input=b"Bru\xcc\x88cke-\xfc\n",
                   stdout=subprocess.PIPE)
t.ok(p.stdout == b"Bru\xcc\x88cke-\xfc\n", "a name that is not UTF-8 stays "
     "as it is", p.stdout)
t.done()
