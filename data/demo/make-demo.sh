#!/bin/sh
# The demo survey: six pass-bys of a three-car metro at 45 to 95 km/h over
# the viaduct track of the reference paper (40 MN/m fasteners every 0.6 m,
# the defaults of data/track-viaduct.params), as an accelerometer on the
# rail foot would record them at 10 kHz, and the campaign's speed log
# (speeds.csv, as a logger's export: ';' and a unit in the header).
#
# Each recording is 20 s of background (pink noise, 50 Hz hum, a DC
# offset) with an 8 s pass-by: the rail acceleration whose PSD is the
# embedded model's (railsynth --model, which has its own interference peaks
# near 656 and 966 Hz, the n = 3 and n = 4 frequencies of the 2.5 m bogie
# wheelbase), and the rail's response to a 30 mm corrugation of 0.15 um
# (railsynth --corrugation), a peak at V/0.03 m that moves with the speed:
# railmatch names its fixed wavelength.  pass03 has one resonance more, at
# 749.8 Hz, the n = 7 frequency of the 6.05 m spacing between wheels that
# are not neighbours, which railmatch leaves out by default: the demo's
# "unexplained" peak (railmatch --all-spacings explains it).  16-bit FLAC,
# full scale 250 m s-2, so railwelch needs --scale 250.
#
# Usage: sh data/demo/make-demo.sh [BUILD-DIR]   (default: build)
# The output is deterministic: the same tools write the same bytes.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
synth=$build/tools/railsynth
test -x "$synth" || { echo "make-demo.sh: no $synth; build first" >&2; exit 1; }

common="-r 10kHz -d 20s --full-scale 250 --model
  --track track-viaduct --vehicle vehicle-metro --corrugation 30mm:0.15um
  --noise 0.05:pink --hum 0.02 --dc 0.1 --passage 6:14 --ramp 1.5s"

printf 'file;speed [km/h];service\r\n' > "$here/speeds.csv"
i=0
for kmh in 45 55 65 75 85 95; do
  i=$((i + 1))
  extra=""
  [ "$i" = 3 ] && extra="--resonance 749.8:60:3"
  # shellcheck disable=SC2086
  "$synth" $common --speed "${kmh}km/h" --seed $((100 + i)) $extra \
    "$here/pass0$i.flac"
  printf 'pass0%d.flac;%d;metro M3\r\n' "$i" "$kmh" >> "$here/speeds.csv"
done
