#!/usr/bin/env bash
# Bring up a real single-node SLURM (munged + slurmctld + slurmd) on localhost
# for CI, without systemd.  Idempotent: if the cluster is already up and
# healthy this script does nothing; if it is half up, it is torn down and
# started again.
#
#   bash .ci/slurm/setup.sh        # install (if needed), configure, start
#   bash .ci/slurm/teardown.sh     # stop what this script started
#
# Knobs (environment):
#   STICKSLIP_SLURM_STATE   state/spool/log dir   (default /var/lib/stickslip-slurm)
#   STICKSLIP_SLURM_RUN     PID files             (default /run/stickslip-slurm)
#   STICKSLIP_SLURM_WAIT    seconds to wait for the node / test job (default 60)
#
# Why things are the way they are (see also the comments in place):
#  * slurm.conf lives at /etc/slurm/slurm.conf, the compiled-in default.  The
#    snakemake slurm-jobstep plugin strips SLURM_* from the environment before
#    its inner `srun`, so a SLURM_CONF pointing elsewhere would break jobs.
#  * no cgroups / systemd here: proctrack/linuxproc + task/none.
#  * no slurmdbd: accounting_storage/none, so `sacct` does not work; status
#    polling must use `squeue`, which keeps finished jobs for MinJobAge s.
set -euo pipefail

T0=$(date +%s.%N)
export LC_ALL=C
# Everything below must talk to *this* cluster's config.
unset SLURM_CONF

STATE_DIR=${STICKSLIP_SLURM_STATE:-/var/lib/stickslip-slurm}
WAIT_S=${STICKSLIP_SLURM_WAIT:-60}
LOG_DIR=$STATE_DIR/log
CONF=/etc/slurm/slurm.conf
MUNGE_KEY=/etc/munge/munge.key
MUNGE_PIDFILE=/run/munge/munged.pid
MIN_JOB_AGE=600 # >= 3 x slurm-init-seconds-before-status-checks in the profile
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=common.sh
source "$HERE/common.sh"

log() { printf '[slurm-setup] %s\n' "$*" >&2; }
elapsed() { awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }

dump_logs() {
	log "---- diagnostics ----"
	local f
	for f in "$LOG_DIR/slurmctld.log" "$LOG_DIR/slurmd.log" \
		"$LOG_DIR/slurmctld.stdout" "$LOG_DIR/slurmd.stdout" \
		"$LOG_DIR/munged.stdout" /var/log/munge/munged.log; do
		if [[ -s $f ]]; then
			echo "==== tail -n 60 $f ====" >&2
			tail -n 60 "$f" >&2 || true
		fi
	done
	[[ -f $PIDS_FILE ]] && { echo "==== $PIDS_FILE ====" >&2; cat "$PIDS_FILE" >&2; }
	echo "==== processes ====" >&2
	pgrep -a -x 'munged|slurmctld|slurmd|slurmstepd' >&2 || true
	echo "==== sinfo ====" >&2
	timeout 10 sinfo -N -l >&2 || true
	timeout 10 scontrol show node >&2 || true
}

die() {
	log "ERROR: $*"
	dump_logs
	exit 1
}

node_name() {
	local n
	n=$(hostname -s 2>/dev/null || true)
	# A node name must be a plain host label; fall back to localhost.
	if [[ -z $n || ! $n =~ ^[A-Za-z0-9][A-Za-z0-9_-]*$ ]]; then n=localhost; fi
	echo "$n"
}
NODE=$(node_name)

# gen_conf: print the slurm.conf for this machine (deterministic).
gen_conf() {
	local topo mem_mb margin real_mem
	# Topology exactly as slurmd sees it (a mismatch drains the node); fall back
	# to nproc if `slurmd -C` is unhappy.
	topo=$(slurmd -C 2>/dev/null | head -n1 | grep -o 'CPUs=[0-9]*.*ThreadsPerCore=[0-9]*' || true)
	[[ -n $topo ]] || topo="CPUs=$(nproc)"
	mem_mb=$(awk '/^MemTotal:/{print int($2/1024)}' /proc/meminfo)
	# Leave room for the OS and the daemons: 10 %, at least 1 GiB.
	margin=$((mem_mb / 10 > 1024 ? mem_mb / 10 : 1024))
	real_mem=$((mem_mb - margin))
	if ((real_mem < 512)); then real_mem=512; fi

	cat <<EOF
# Written by .ci/slurm/setup.sh -- single-node CI cluster, do not edit by hand.
ClusterName=stickslip
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$STATE_DIR/slurmctld
SlurmdSpoolDir=$STATE_DIR/slurmd
SlurmctldPidFile=$RUN_DIR/slurmctld.pid
SlurmdPidFile=$RUN_DIR/slurmd.pid
SlurmctldLogFile=$LOG_DIR/slurmctld.log
SlurmdLogFile=$LOG_DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
# No cgroups and no systemd on this machine.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
# Per-CPU (not per-core) allocation so two 1-CPU jobs share the node even on
# a machine with 2 threads per core; memory is a consumable resource.
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
# Without this a job with no --mem gets the whole node's memory and blocks
# every other job.
DefMemPerCPU=512
# No slurmdbd: no accounting, sacct does not work -> poll with squeue.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Keep finished jobs visible to squeue for $MIN_JOB_AGE s (status polling).
MinJobAge=$MIN_JOB_AGE
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
Waittime=0
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$NODE $topo RealMemory=$real_mem State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

node_state() { timeout 10 sinfo -h -N -n "$NODE" -o '%t' 2>/dev/null | head -n1; }

test_job() { timeout 30 srun -N1 -n1 -t 1 --mem=16 -J stickslip-setup-probe true; }

healthy() {
	[[ -f $PIDS_FILE ]] || return 1
	local name pid
	for name in munged slurmctld slurmd; do
		pid=$(awk -v n="$name" '$1==n{print $2}' "$PIDS_FILE")
		# munged may be one we did not start (recorded as "-").
		if [[ $name == munged && $pid == - ]]; then continue; fi
		pid_alive "$pid" "$name" || return 1
	done
	# A changed config (this script edited, machine resized) means restart.
	[[ -f $CONF && "$(cat "$CONF")" == "$(gen_conf)" ]] || return 1
	munge -n 2>/dev/null | unmunge >/dev/null 2>&1 || return 1
	timeout 10 scontrol ping 2>/dev/null | grep -q 'is UP' || return 1
	case "$(node_state)" in idle | mix | alloc) ;; *) return 1 ;; esac
	test_job >/dev/null 2>&1 || return 1
}

# ---------------------------------------------------------------- fast path
if command -v slurmctld >/dev/null 2>&1 && healthy; then
	log "SLURM already up and healthy on node $NODE; nothing to do ($(elapsed) s)"
	exit 0
fi

# Half-up (some daemon dead, stale PID file, changed config, ...): stop what
# we recorded (a no-op when there is nothing).
if [[ -f $PIDS_FILE || -f $RUN_DIR/slurmctld.pid || -f $RUN_DIR/slurmd.pid ]]; then
	log "cluster is not (fully) up or not healthy: tearing down what is left first"
	bash "$HERE/teardown.sh"
fi

# ------------------------------------------------------------------ install
need_install=0
for b in slurmctld slurmd srun sinfo squeue sbatch munged munge unmunge; do
	command -v "$b" >/dev/null 2>&1 || need_install=1
done
if ((need_install)); then
	export DEBIAN_FRONTEND=noninteractive
	pkgs=(slurm-wlm munge)
	# --no-install-recommends: 9 packages instead of ~43 (hdf5, rrd, ipmi,
	# rocm ... plugins that nobody here needs).
	apt_install() {
		apt-get install -y -q --no-install-recommends \
			-o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold \
			"${pkgs[@]}"
	}
	cand=$(apt-cache policy slurm-wlm 2>/dev/null | awk '/Candidate:/{print $2}')
	if [[ -z $cand || $cand == "(none)" ]]; then
		log "apt-get update (no candidate for slurm-wlm)"
		apt-get update -q
	fi
	log "apt-get install ${pkgs[*]}"
	if ! apt_install; then
		# Stale package lists (404 on a superseded .deb): refresh and retry.
		log "install failed; apt-get update and retry"
		apt-get update -q
		apt_install
	fi
	log "installed ($(elapsed) s)"
fi

id munge >/dev/null 2>&1 || die "user 'munge' missing after install"

# Daemons we did not start (or whose PID files are lost) would hold the ports.
for name in slurmctld slurmd; do
	for p in $(pgrep -x "$name" || true); do
		# zombies awaiting reaping by PID 1 do not count
		if pid_alive "$p" "$name"; then
			die "a $name not started by this script is running (pid $p); stop it first"
		fi
	done
done
mkdir -p "$STATE_DIR/slurmctld" "$STATE_DIR/slurmd" "$LOG_DIR" "$RUN_DIR" /etc/slurm
chmod 0755 "$STATE_DIR" "$RUN_DIR"

# -------------------------------------------------------------------- munge
# Without systemd nobody creates the runtime dir (normally tmpfiles.d).
install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge
install -d -o munge -g munge -m 0700 /var/log/munge
install -d -o munge -g munge -m 0755 /run/munge
if [[ ! -s $MUNGE_KEY ]]; then
	log "creating $MUNGE_KEY"
	umask 077
	dd if=/dev/urandom of="$MUNGE_KEY" bs=1024 count=1 status=none
	umask 022
fi
# munged refuses a key that is readable by others or not owned by its user.
chown munge:munge "$MUNGE_KEY"
chmod 0400 "$MUNGE_KEY"

munged_pid=-
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
	# A working munged we did not start (e.g. a package postinst started it
	# where policy-rc.d allows that).  Use it, but do not own it.
	log "munged already running (pid $(cat "$MUNGE_PIDFILE" 2>/dev/null || echo '?')), not ours; reusing it, teardown will leave it"
else
	rm -f "$MUNGE_PIDFILE"
	# Run as the munge user (munged refuses root-owned setups unless --force);
	# it daemonizes and writes its PID file.
	runuser -u munge -- /usr/sbin/munged </dev/null >>"$LOG_DIR/munged.stdout" 2>&1 ||
		die "munged failed to start"
	for _ in $(seq 1 50); do
		[[ -s $MUNGE_PIDFILE ]] && munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
		sleep 0.1
	done
	munged_pid=$(cat "$MUNGE_PIDFILE" 2>/dev/null || true)
	pid_alive "$munged_pid" munged || die "munged did not come up"
fi

# ------------------------------------------------------------- slurm.conf

new_conf=$(gen_conf)
if [[ ! -f $CONF ]] || [[ "$(cat "$CONF")" != "$new_conf" ]]; then
	printf '%s\n' "$new_conf" >"$CONF"
	chmod 0644 "$CONF"
	log "wrote $CONF: $(grep '^NodeName=' "$CONF")"
fi

# ------------------------------------------------------------ slurm daemons

rm -f "$RUN_DIR/slurmctld.pid" "$RUN_DIR/slurmd.pid"
# -c: start from a clean state (no jobs or node states left from a previous
# run, e.g. jobs killed by teardown).  stdio to files, never to our caller's
# pipes (a CI runner would otherwise wait for EOF on them).
slurmctld -c </dev/null >>"$LOG_DIR/slurmctld.stdout" 2>&1 || die "slurmctld failed to start"
slurmd -c -N "$NODE" </dev/null >>"$LOG_DIR/slurmd.stdout" 2>&1 || die "slurmd failed to start"

read_pidfile() { # FILE NAME
	local p
	for _ in $(seq 1 50); do
		p=$(cat "$1" 2>/dev/null || true)
		if pid_alive "$p" "$2"; then
			echo "$p"
			return 0
		fi
		sleep 0.1
	done
	return 1
}
ctld_pid=$(read_pidfile "$RUN_DIR/slurmctld.pid" slurmctld) || die "slurmctld exited right after start"
slurmd_pid=$(read_pidfile "$RUN_DIR/slurmd.pid" slurmd) || die "slurmd exited right after start"

{
	echo "munged $munged_pid"
	echo "slurmctld $ctld_pid"
	echo "slurmd $slurmd_pid"
} >"$PIDS_FILE.tmp"
mv "$PIDS_FILE.tmp" "$PIDS_FILE"
log "started: munged=$munged_pid slurmctld=$ctld_pid slurmd=$slurmd_pid (pids in $PIDS_FILE)"

# ------------------------------------------------------------------ wait
deadline=$(($(date +%s) + WAIT_S))
state=
while :; do
	pid_alive "$ctld_pid" slurmctld || die "slurmctld died"
	pid_alive "$slurmd_pid" slurmd || die "slurmd died"
	state=$(node_state || true)
	[[ $state == idle ]] && break
	(($(date +%s) < deadline)) || die "node $NODE not idle after ${WAIT_S}s (state: '${state}')"
	sleep 0.5
done
log "node $NODE is idle ($(elapsed) s); running test job"
ok=0
out="no time left before the ${WAIT_S}s deadline"
while (($(date +%s) < deadline)); do
	if out=$(test_job 2>&1); then
		ok=1
		break
	fi
	sleep 1
done
((ok)) || die "test job 'srun -N1 -n1 true' failed: $out"

log "SLURM is up: node $NODE, partition debug, $(elapsed) s"
