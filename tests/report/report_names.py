"""railreport's text shows names as a terminal can take them: the control
characters of a record's source or channel %XX-escaped as railstore ls
shows them (an ESC never reaches the terminal, a newline never splits a
heading); and its lines at most 100 terminal columns where names are of
East Asian wide characters (two columns each, as unicodedata counts
them), broken between whole characters."""

import unicodedata

from railtest import Tap, block_text, run

t = Tap()
COLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
        "amplification", "prominence_db", "level_db", "significant",
        "pred_kind"]
nan = float("nan")
ROWS = [[655.1, 656.0, -0.9, 3, 2.5, 1e-3, 5.8, 48.7, 80, 1, 0],
        [551.8, nan, nan, nan, nan, nan, nan, 3.7, 60, 0, nan]]


def matches(record, meta):
    return block_text("matches", record, COLS, ["1"] * len(COLS), ROWS,
                      [("speed_mps", "16.6666667"), ("param_b", "1.25")] +
                      meta)


# --- Control characters (the stream carries them %XX-escaped) ---------------
inp = (matches("esc/ch1", [("source", "p%1B[31mRED.wav"),
                           ("channel", "1%0A2%7F")]) +
       matches("nl/ch1", [("source", "pass%0D%0A01 50%25.wav")]))
p = run(["railreport"], input=inp)
out = p.stdout
t.ok(p.returncode == 0, "railreport on sources with control characters "
     "exits 0 (%d: %s)" % (p.returncode, p.stderr.decode(errors="replace")))
bad = sorted({c for c in out if (c < 0x20 and c != 0x0a) or c == 0x7f})
t.ok(not bad, "no control character but the line ends in the text "
     "(found %s)" % ["%02X" % c for c in bad])
lines = out.decode().split("\n")
t.ok("  p%1B[31mRED.wav, channel 1%0A2%7F, 60.0 km/h; 2 peaks, 1 explained"
     in lines, "the ESC and the newline of a heading shown as %1B, %0A, "
     "%7F, on one line")
t.ok("  pass%0D%0A01 50%25.wav, 60.0 km/h; 2 peaks, 1 explained" in lines,
     "a CR LF in a source shown as %0D%0A and its '%' as %25, as "
     "railstore ls shows a value")


# --- Wide characters: columns, not code points ------------------------------
def columns(line):
    return sum(2 if unicodedata.east_asian_width(c) in "WF" else
               0 if unicodedata.combining(c) else 1 for c in line)


CJK = "鉄道振動測定" * 12
inp = (matches("cjk/" + CJK[:30] + "/ch1",
               [("source", "cjk/" + CJK[:30] + ".wav")]) +
       matches("cjk/" + CJK + "/ch1", [("source", CJK + ".wav")]))
p = run(["railreport"], input=inp)
text = p.stdout.decode("utf-8")
lines = text.split("\n")
wide = [(columns(x), x[:20]) for x in lines if columns(x) > 100]
t.ok(p.returncode == 0 and not wide, "names of CJK characters: every line "
     "at most 100 columns (widest %d)" % max(map(columns, lines)), wide)
# The long name comes back whole from its lines (a character is never cut:
# the output is UTF-8 and the name's characters all there, in order).
joined = "".join(x.strip() for x in lines)
t.ok(("cjk/" + CJK + "/ch1") in joined and (CJK + ".wav") in joined,
     "the long name and its source whole across their lines")
t.done()
