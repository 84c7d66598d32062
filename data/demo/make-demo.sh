#!/bin/sh
# The demo survey: three pass-bys of a three-car metro at 60 km/h over the
# viaduct track of the reference paper (40 MN/m fasteners every 0.6 m, the
# defaults of data/track-viaduct.params), as an accelerometer on the rail
# foot would record them at 10 kHz.  Each recording is 20 s of background
# (pink noise, 50 Hz hum, a DC offset) with an 8 s pass-by: the rail
# acceleration whose PSD is the embedded model's (railsynth --model, which
# has its own interference peaks near 656 and 966 Hz, the n = 3 and n = 4
# frequencies of the 2.5 m bogie wheelbase) plus one resonance per run at
# another frequency the model predicts for a spacing of the train
# (railmodel predict): 597.9 Hz (n = 4, 3.55 m), 749.8 Hz (n = 7, 6.05 m)
# and 817.6 Hz (n = 5, 3.55 m).  6.05 m separates wheels that are not
# neighbours, which railmatch leaves out by default: the 749.8 Hz peak of
# pass02 is the demo's "unexplained" one (railmatch --all-spacings explains
# it).  16-bit FLAC, full scale 250 m s-2, so
# railwelch needs --scale 250.
#
# Usage: sh data/demo/make-demo.sh [BUILD-DIR]   (default: build)
# The output is deterministic: the same tools write the same bytes.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
synth=$build/tools/railsynth
test -x "$synth" || { echo "make-demo.sh: no $synth; build first" >&2; exit 1; }

common="-r 10kHz -d 20s --full-scale 250 --model --speed 60km/h
  --track track-viaduct --vehicle vehicle-metro
  --noise 0.05:pink --hum 0.02 --dc 0.1 --passage 6:14 --ramp 1.5s"

# shellcheck disable=SC2086
"$synth" $common --seed 101 --resonance 597.9:60:3 "$here/pass01.flac"
# shellcheck disable=SC2086
"$synth" $common --seed 102 --resonance 749.8:60:3 "$here/pass02.flac"
# shellcheck disable=SC2086
"$synth" $common --seed 103 --resonance 817.6:60:3 "$here/pass03.flac"
