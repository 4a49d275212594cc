#!/usr/bin/env bash
# slurm-local.sh start|stop|status — a real single-node Slurm cluster on this
# machine, for the integration test and for users (Debian 12, as root, no
# systemd needed).
#
#   start   installs slurm-wlm with apt-get if slurmctld/sbatch are missing,
#           writes $DIR/slurm.conf (one node "localhost" with all CPUs, one
#           default partition "debug", no accounting), starts its own munged
#           (key, socket and pid file in $DIR/munge; the system's munged and
#           /etc/munge are not used), slurmctld and slurmd, and waits (up to
#           MUSCLELAB_SLURM_TIMEOUT s, default 60) until sinfo shows the node
#           idle; if it does not, prints the logs' tails, stops what it
#           started and exits 1. Already running: says so, exits 0.
#           Prints `export SLURM_CONF=$DIR/slurm.conf` on stdout, so
#               eval "$(scripts/slurm-local.sh start)"
#           sets it in the calling shell.
#   stop    cancels the cluster's jobs, SIGKILLs the processes of job steps
#           still running after 3 s, stops the daemons it started (pid files
#           in $DIR), removes the /etc/slurm/slurm.conf link if it made it.
#           Leaves no process behind; idempotent. See docs/SLURM-LOCAL.md.
#   status  prints sinfo; exit 0 if the cluster is up, 1 if not.
#
# Environment:
#   MUSCLELAB_SLURM_DIR      state directory $DIR, default /tmp/musclelab-slurm
#                            (logs in $DIR/log, job state in $DIR/state, kept
#                            across stop/start)
#   MUSCLELAB_SLURM_TIMEOUT  seconds start waits for the node, default 60
#   MUSCLELAB_SLURM_KILLWAIT KillWait: seconds from SIGTERM to SIGKILL on
#                            scancel, default 30 (Slurm's default)
#   MUSCLELAB_SLURM_PORT     slurmctld's port, default 6817; slurmd's is +1
# These are read by start (and the DIR by all); they end up in slurm.conf.
#
# /etc/slurm/slurm.conf: so that plain `sbatch`, `squeue`, ... work without
# SLURM_CONF, start makes /etc/slurm/slurm.conf a symbolic link to
# $DIR/slurm.conf, but ONLY if that path does not exist or already is a
# symbolic link into $DIR (one this script made). It never touches a real
# file there. stop removes the link again.
#
# Messages go to stderr; stdout carries only the `export SLURM_CONF=...` line
# (start) and the sinfo output (status).
set -euo pipefail

DIR=${MUSCLELAB_SLURM_DIR:-/tmp/musclelab-slurm}
TIMEOUT=${MUSCLELAB_SLURM_TIMEOUT:-60}
KILLWAIT=${MUSCLELAB_SLURM_KILLWAIT:-30}
PORT=${MUSCLELAB_SLURM_PORT:-6817} # slurmctld; slurmd listens on PORT+1
CONF=$DIR/slurm.conf
ETC_CONF=/etc/slurm/slurm.conf
NODE=localhost

say() { printf 'slurm-local: %s\n' "$*" >&2; }
die() { say "error: $*"; exit 1; }

# pid from a pid file, if that process is still alive
live_pid() {
    local f=$1 pid
    [[ -s $f ]] || return 1
    pid=$(<"$f")
    [[ $pid =~ ^[0-9]+$ ]] || return 1
    kill -0 "$pid" 2>/dev/null || return 1
    printf '%s\n' "$pid"
}

node_state() {
    SLURM_CONF=$CONF timeout 5 sinfo -h -N -n "$NODE" -o '%t' 2>/dev/null | head -n1
}

is_up() {
    [[ -f $CONF ]] || return 1
    live_pid "$DIR/munge/munged.pid" >/dev/null || return 1
    live_pid "$DIR/run/slurmctld.pid" >/dev/null || return 1
    live_pid "$DIR/run/slurmd.pid" >/dev/null || return 1
    local st
    st=$(node_state) || return 1
    [[ -n $st && $st != down* && $st != unk* ]]
}

ensure_installed() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null &&
        command -v sbatch >/dev/null && command -v munged >/dev/null; then
        return 0
    fi
    [[ $(id -u) -eq 0 ]] || die "slurm-wlm is not installed and installing it needs root"
    say "installing slurm-wlm with apt-get (this takes a minute)"
    export DEBIAN_FRONTEND=noninteractive
    if ! apt-get install -y slurm-wlm >&2; then
        say "apt-get install failed; running apt-get update and trying again"
        apt-get update >&2
        apt-get install -y slurm-wlm >&2
    fi
}

make_munge_key() {
    local key=$1
    [[ -s $key ]] && return 0
    if command -v mungekey >/dev/null; then
        mungekey --create --keyfile="$key" >&2
    elif command -v create-munge-key >/dev/null && [[ ! -e /etc/munge/munge.key ]]; then
        # old munge: only writes /etc/munge/munge.key
        create-munge-key >&2
        cp /etc/munge/munge.key "$key"
    else
        dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
    fi
    chmod 0600 "$key"
}

write_conf() {
    local cpus mem
    cpus=$(nproc)
    # RealMemory as slurmd itself measures it (a larger value drains the node)
    mem=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n1)
    [[ -n $mem ]] || mem=1
    cat >"$CONF" <<EOF
# Written by scripts/slurm-local.sh (musclelab): single-node cluster, no accounting.
ClusterName=musclelab
SlurmctldHost=$NODE
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket,cred_expire=10
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
KillWait=$KILLWAIT
MinJobAge=300
SchedulerParameters=batch_sched_delay=0,sched_interval=2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

link_etc_conf() {
    if [[ -L $ETC_CONF ]]; then
        case $(readlink "$ETC_CONF") in
            "$DIR"/*) ;;
            *) say "$ETC_CONF is a link that is not ours; left alone (use SLURM_CONF)"; return 0 ;;
        esac
    elif [[ -e $ETC_CONF ]]; then
        say "$ETC_CONF exists; left alone (use SLURM_CONF)"
        return 0
    fi
    if mkdir -p "$(dirname "$ETC_CONF")" 2>/dev/null && ln -sfn "$CONF" "$ETC_CONF" 2>/dev/null; then
        say "linked $ETC_CONF -> $CONF"
    else
        say "could not link $ETC_CONF (use SLURM_CONF)"
    fi
}

unlink_etc_conf() {
    if [[ -L $ETC_CONF && $(readlink "$ETC_CONF") == "$CONF" ]]; then
        rm -f "$ETC_CONF"
        say "removed link $ETC_CONF"
    fi
}

print_tails() {
    local f
    for f in "$DIR"/log/munged.log "$DIR"/log/slurmctld.log "$DIR"/log/slurmd.log; do
        [[ -f $f ]] || continue
        say "---- last lines of $f"
        tail -n 25 "$f" >&2
    done
}

cmd_start() {
    if is_up; then
        say "already running (state in $DIR)"
        printf 'export SLURM_CONF=%s\n' "$CONF"
        return 0
    fi
    ensure_installed
    # leftovers of a half-started or crashed cluster
    stop_daemons quiet
    mkdir -p "$DIR"/munge "$DIR"/state "$DIR"/spool "$DIR"/run "$DIR"/log
    chmod 0711 "$DIR"/munge  # socket reachable by all, key file itself 0600
    make_munge_key "$DIR/munge/munge.key"
    write_conf

    say "starting munged"
    munged --force \
        --key-file="$DIR/munge/munge.key" \
        --socket="$DIR/munge/munge.socket" \
        --pid-file="$DIR/munge/munged.pid" \
        --seed-file="$DIR/munge/munged.seed" \
        --log-file="$DIR/log/munged.log" ||
        start_failed "munged did not start"

    say "starting slurmctld"
    slurmctld -f "$CONF" || start_failed "slurmctld did not start"
    say "starting slurmd"
    slurmd -f "$CONF" -N "$NODE" || start_failed "slurmd did not start"

    link_etc_conf

    local t0=$SECONDS st=""
    while ((SECONDS - t0 < TIMEOUT)); do
        st=$(node_state || true)
        if [[ $st == idle ]]; then
            say "up: node $NODE idle after $((SECONDS - t0))s; config $CONF"
            say "client commands need: export SLURM_CONF=$CONF (or the $ETC_CONF link)"
            printf 'export SLURM_CONF=%s\n' "$CONF"
            return 0
        fi
        if ((SECONDS - t0 >= 2)); then
            live_pid "$DIR/run/slurmctld.pid" >/dev/null || start_failed "slurmctld exited"
            live_pid "$DIR/run/slurmd.pid" >/dev/null || start_failed "slurmd exited"
        fi
        sleep 1
    done
    start_failed "node $NODE not idle after ${TIMEOUT}s (state: '${st:-none}')"
}

# print the logs' tails, stop what was started, exit 1
start_failed() {
    say "error: $1"
    print_tails
    say "stopping what was started; the logs stay in $DIR/log"
    stop_daemons quiet
    unlink_etc_conf
    exit 1
}

# stop_pid NAME PIDFILE: SIGTERM, wait up to 15 s, then SIGKILL
stop_pid() {
    local name=$1 file=$2 pid i
    if pid=$(live_pid "$file"); then
        [[ ${3:-} == quiet ]] || say "stopping $name (pid $pid)"
        kill -TERM "$pid" 2>/dev/null || true
        for ((i = 0; i < 150; i++)); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            say "$name (pid $pid) still alive; SIGKILL"
            kill -KILL "$pid" 2>/dev/null || true
        fi
    fi
    rm -f "$file"
}

# pids of the live slurmstepd processes of THIS cluster: their environment
# carries SLURM_CONF=$CONF
our_steps() {
    local p env
    for p in /proc/[0-9]*; do
        [[ $(cat "$p/comm" 2>/dev/null) == slurmstepd ]] || continue
        env=$({ tr '\0' '\n' <"$p/environ"; } 2>/dev/null) || continue
        grep -qxF "SLURM_CONF=$CONF" <<<"$env" && printf '%s\n' "${p#/proc/}"
    done
    return 0
}

# SIGKILL the job processes of our job steps (each step runs them in a session
# of its own, led by a child of slurmstepd), give slurmstepd 5 s to wind up,
# then SIGKILL slurmstepd itself
kill_steps() {
    local pids p c sid i
    pids=$(our_steps)
    [[ -n $pids ]] || return 0
    say "killing the processes of job steps still running: $(tr '\n' ' ' <<<"$pids")"
    for p in $pids; do
        for c in $(pgrep -P "$p" || true); do
            sid=$(ps -o sid= -p "$c" 2>/dev/null | tr -d ' ') || continue
            if [[ -n $sid && $sid != 0 ]]; then pkill -KILL -s "$sid" 2>/dev/null || true; fi
        done
    done
    for ((i = 0; i < 50; i++)); do
        [[ -z $(our_steps) ]] && return 0
        sleep 0.1
    done
    for p in $(our_steps); do kill -KILL "$p" 2>/dev/null || true; done
}

stop_daemons() {
    local quiet=${1:-}
    stop_pid slurmd "$DIR/run/slurmd.pid" "$quiet"
    stop_pid slurmctld "$DIR/run/slurmctld.pid" "$quiet"
    stop_pid munged "$DIR/munge/munged.pid" "$quiet"
    kill_steps
}

cmd_stop() {
    local ids i
    if [[ -f $CONF ]] && live_pid "$DIR/run/slurmctld.pid" >/dev/null; then
        ids=$(SLURM_CONF=$CONF timeout 10 squeue -h -o '%A' 2>/dev/null || true)
        if [[ -n $ids ]]; then
            say "cancelling jobs: $(tr '\n' ' ' <<<"$ids")"
            # shellcheck disable=SC2086 # word splitting wanted: one id a word
            SLURM_CONF=$CONF timeout 10 scancel $ids 2>/dev/null || true
            # jobs that exit on SIGTERM are gone in a moment; the rest get SIGKILL
            for ((i = 0; i < 30; i++)); do
                [[ -z $(SLURM_CONF=$CONF timeout 10 squeue -h -t R,CG,PD -o '%A' 2>/dev/null) ]] && break
                sleep 0.1
            done
        fi
    fi
    kill_steps
    if [[ ! -d $DIR ]]; then
        say "not running (no $DIR)"
        unlink_etc_conf
        return 0
    fi
    stop_daemons
    unlink_etc_conf
    say "stopped (state and logs kept in $DIR)"
}

cmd_status() {
    if is_up; then
        SLURM_CONF=$CONF sinfo
        say "up; export SLURM_CONF=$CONF"
        return 0
    fi
    say "not running (state dir $DIR)"
    return 1
}

case ${1:-} in
    start) cmd_start ;;
    stop) cmd_stop ;;
    status) cmd_status ;;
    *)
        echo "usage: $0 start|stop|status   (state dir: \$MUSCLELAB_SLURM_DIR, default /tmp/musclelab-slurm)" >&2
        exit 2
        ;;
esac
