# Shared by setup.sh and teardown.sh (sourced): where the PIDs are kept, and
# how to tell that a recorded daemon still runs.

RUN_DIR=${STICKSLIP_SLURM_RUN:-/run/stickslip-slurm}
PIDS_FILE=$RUN_DIR/pids

# pid_alive PID NAME: true if PID is alive and really is NAME (guards
# against PID reuse after a machine restore).
pid_alive() {
	local pid=$1 name=$2
	[[ $pid =~ ^[0-9]+$ ]] || return 1
	[[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$name" ]] || return 1
	# A zombie (exited, not yet reaped) is dead.
	local st
	st=$(sed 's/.*) //' "/proc/$pid/stat" 2>/dev/null | cut -d' ' -f1)
	[[ -n $st && $st != Z ]]
}
