#!/usr/bin/env bash
# Stop the daemons started by .ci/slurm/setup.sh, by their recorded PIDs
# (TERM, then KILL after a bounded wait).  Idempotent: with nothing running
# and no PID file it just says so.  Never kills by name.
set -euo pipefail

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
GRACE_S=${STICKSLIP_SLURM_GRACE:-10}

log() { printf '[slurm-teardown] %s\n' "$*" >&2; }


# Collect "name pid" pairs: the PID file first; the daemons' own PID files as
# a fallback (PID file lost, or setup died between start and recording).
declare -A want=()
if [[ -f $PIDS_FILE ]]; then
	while read -r name pid _; do
		[[ -n ${name:-} && ${pid:-} != - ]] && want[$name]=$pid
	done <"$PIDS_FILE"
fi
for name in slurmctld slurmd; do
	if [[ -z ${want[$name]:-} && -f $RUN_DIR/$name.pid ]]; then
		want[$name]=$(cat "$RUN_DIR/$name.pid" 2>/dev/null || true)
	fi
done

# Job steps (slurmstepd) outlive slurmd by design: cancel every job first and
# wait (bounded) until none is running, so nothing is left behind.
if [[ -n ${want[slurmctld]:-} ]] && pid_alive "${want[slurmctld]}" slurmctld; then
	unset SLURM_CONF
	mapfile -t jobs < <(timeout 10 squeue -h -t RUNNING,PENDING,COMPLETING,SUSPENDED -o %i 2>/dev/null || true)
	if ((${#jobs[@]})); then
		log "cancelling jobs: ${jobs[*]}"
		timeout 10 scancel --full "${jobs[@]}" 2>/dev/null || true
		for _ in $(seq 1 $((GRACE_S * 2))); do
			[[ -z $(timeout 10 squeue -h -t RUNNING,COMPLETING,SUSPENDED -o %i 2>/dev/null || true) ]] && break
			sleep 0.5
		done
	fi
fi

# slurmd first, then the controller, then munge.
stopped=0
for name in slurmd slurmctld munged; do
	pid=${want[$name]:-}
	[[ -n $pid ]] || continue
	if ! pid_alive "$pid" "$name"; then
		log "$name ($pid) not running"
		continue
	fi
	kill -TERM "$pid" 2>/dev/null || true
	for _ in $(seq 1 $((GRACE_S * 10))); do
		pid_alive "$pid" "$name" || break
		sleep 0.1
	done
	if pid_alive "$pid" "$name"; then
		log "$name ($pid) ignored TERM for ${GRACE_S}s; KILL"
		kill -KILL "$pid" 2>/dev/null || true
		for _ in $(seq 1 20); do
			pid_alive "$pid" "$name" || break
			sleep 0.1
		done
	fi
	if pid_alive "$pid" "$name"; then
		log "WARNING: $name ($pid) still alive"
	else
		stopped=$((stopped + 1))
	fi
done

# The daemons are children of PID 1, which may reap them only a few seconds
# later; until then they show as <defunct> in `pgrep -a slurm`.  Give it a
# bounded moment so that "nothing left" holds when we return.
for _ in $(seq 1 $((GRACE_S * 10))); do
	left=0
	for name in slurmd slurmctld munged; do
		pid=${want[$name]:-}
		[[ -n $pid && -e /proc/$pid ]] && left=1
	done
	((left)) || break
	sleep 0.1
done
if ((left)); then log "note: exited daemon(s) not yet reaped by PID 1 (zombies), harmless"; fi

rm -f "$PIDS_FILE" "$RUN_DIR/slurmctld.pid" "$RUN_DIR/slurmd.pid"
log "stopped $stopped daemon(s)"
