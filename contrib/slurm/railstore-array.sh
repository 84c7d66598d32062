#!/bin/bash
# railstore-array.sh: a campaign through railwelch | railpeaks | railmatch
# on a Slurm cluster, one shard per array task, merged into one survey
# store when every task has ended, and checked complete (rail-store(5),
# CAMPAIGNS ON MANY MACHINES).
#
#   railstore-array.sh [-b FILES | -t TASKS] LIST SURVEY [RAILWELCH OPTION ...]
#
# LIST names the recordings, one path per line (names may hold spaces and
# quotes; a name with a line break cannot be listed; empty lines are
# skipped).  SURVEY is the store
# to merge into; the shards are SURVEY's name with .shardN.h5 in its
# folder, where the records get the same names as in SURVEY.  Each task
# takes FILES recordings (default 25), so the array has as many tasks as
# the list needs, and no task without work; -t TASKS makes at most TASKS
# tasks, each of the batch the longest of TASKS tasks would have
# (FILES = the recordings / TASKS, rounded up: as soon done, with fewer
# tasks to start), for example one task per core of the cluster: Slurm
# takes seconds to start a task that waits for a core, the work of
# hundreds of short recordings.
# The options after SURVEY go to railwelch (for example --meta-file
# speeds.csv).
#
# Run it again with the same arguments after a task failed (killed, out
# of time, a bad file): each task skips the recordings its shard has
# complete, and the merge adds what was missing.  Edit the #SBATCH lines
# for your cluster; sbatch options given on the command line override
# them (see sbatch(1)).
#
#SBATCH --job-name=railstore
#SBATCH --time=01:00:00
#SBATCH --mem=2G
#SBATCH --cpus-per-task=1
#SBATCH --output=railstore-%A_%a.out
set -euo pipefail

die() {
	printf 'railstore-array.sh: %s\n' "$*" >&2
	exit 1
}

# The analysis of one task's recordings into its shard; stdout's text is
# not kept, the store holds every table (railstore export).
pipeline() {
	local shard=$1
	shift
	railwelch -o "$shard" "${welch_opts[@]}" -- "$@" |
		railpeaks | railmatch > /dev/null
}

# One array task: the FILES recordings from line TASK * FILES of LIST.
task() {
	local list=$1 survey=$2 per=$3
	shift 3
	welch_opts=("$@")
	local id=${SLURM_ARRAY_TASK_ID:?not in a Slurm array task}
	local shard=${survey%.h5}.shard$id.h5
	local -a all todo=()
	local f i

	# The recordings are the lines that are not empty, as submit counts.
	mapfile -t all < <(grep . "$list" || true)
	# One task at a time on a shard: a rerun started while an earlier
	# one still runs waits for it, then skips what it did.
	exec 9>> "$shard.lock"
	flock 9 || printf 'railstore-array.sh: %s: cannot lock; go on\n' \
		"$shard" >&2
	for ((i = id * per; i < (id + 1) * per && i < ${#all[@]}; i++)); do
		f=${all[i]}
		# Complete in the shard already (a rerun): skipped.
		if [ -e "$shard" ] && printf '%s\n' "$f" |
			railstore check --inputs - "$shard" > /dev/null 2>&1; then
			continue
		fi
		todo+=("$f")
	done
	printf 'task %s: %d of its recordings to do\n' "$id" "${#todo[@]}"
	[ "${#todo[@]}" -eq 0 ] || pipeline "$shard" "${todo[@]}"
}

# After every task, whatever its outcome: merge the shards there are,
# then fail unless every recording of LIST has its complete record.
merge() {
	local list=$1 survey=$2
	local -a shards=()
	local s

	for s in "${survey%.h5}".shard*.h5; do
		[ -e "$s" ] && shards+=("$s")
	done
	[ "${#shards[@]}" -eq 0 ] || railstore merge -o "$survey" "${shards[@]}"
	railstore check --inputs "$list" "$survey"
}

submit() {
	local per=25 want= list survey n tasks jid here

	here=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")

	case ${1-} in
	-b)
		per=${2:?-b needs a number of files}
		shift 2
		case $per in
		'' | *[!0-9]* | 0*) die "-b $per: a positive number of files" ;;
		esac
		;;
	-t)
		want=${2:?-t needs a number of tasks}
		shift 2
		case $want in
		'' | *[!0-9]* | 0*) die "-t $want: a positive number of tasks" ;;
		esac
		;;
	esac
	[ $# -ge 2 ] || die "usage: railstore-array.sh [-b FILES | -t TASKS]" \
		"LIST SURVEY [RAILWELCH OPTION ...]"
	list=$1 survey=$2
	[ -r "$list" ] || die "$list: cannot read"
	case $survey in
	*.h5) ;;
	*) die "$survey: the survey's name ends in .h5" ;;
	esac
	n=$(grep -c . "$list" || true)
	[ "$n" -gt 0 ] || die "$list: no recordings"
	[ -z "$want" ] || per=$(((n + want - 1) / want))
	tasks=$(((n + per - 1) / per))
	jid=$(sbatch --parsable --array=0-$((tasks - 1)) "$here" task \
		"$list" "$survey" "$per" "${@:3}")
	jid=${jid%%;*}
	printf 'array job %s: %d tasks of up to %d recordings\n' "$jid" \
		"$tasks" "$per"
	# --wait (RAILSTORE_WAIT=1): return when the merge has ended, with
	# its status.
	sbatch --parsable --dependency=afterany:"$jid" --job-name=railmerge \
		--output="${survey%.h5}.merge-%j.out" \
		${RAILSTORE_WAIT:+--wait} "$here" merge "$list" "$survey"
}

case ${1-} in
task)
	shift
	task "$@"
	;;
merge)
	shift
	merge "$@"
	;;
*)
	submit "$@"
	;;
esac
