#!/usr/bin/env bash
# shellcheck disable=SC2317  # functions run from traps and wait_until
# Throw-away single-node Slurm cluster on localhost, for CI.
#
#   tests/slurm/cluster.sh run [--] CMD [ARGS...]
#
# Installs the Debian packages it lacks (Slurm 22.05 in Debian 12, munge,
# MariaDB), starts munged, a private mariadbd, slurmdbd, slurmctld and slurmd,
# registers cluster, account and user with sacctmgr, waits for the node to be
# idle, runs CMD, then stops every daemon it started by PID and removes what it
# created. It exits with CMD's status, 2 if it refuses to run (a Slurm or munge
# set-up that is not its own is present), 3 if the cluster does not come up.
#
# CMD sees SLURM_CONF and TEST_SLURM_ACCOUNT, TEST_SLURM_PARTITION,
# TEST_SLURM_STATE (the state folder). TEST_SLURM_KEEP=1 keeps that folder.
set -euo pipefail

readonly ME=cluster.sh
readonly CLUSTER=piperobot
readonly ACCOUNT=piperobot
readonly PARTITION=debug
readonly PORTS=(6817 6818 6819)   # slurmctld, slurmd, slurmdbd
# The Slurm clients only look for munged on its default socket.
readonly MUNGE_DIR=/run/munge
readonly MUNGE_SOCKET=$MUNGE_DIR/munge.socket.2
# srun inside a batch job reads this path whatever SLURM_CONF says.
readonly ETC_CONF=/etc/slurm/slurm.conf
readonly PACKAGES=(munge slurmctld slurmd slurmdbd slurm-client
    mariadb-server-core mariadb-client-core)

usage() {
    echo "usage: $ME run [--] CMD [ARGS...]" >&2
    exit 2
}

refuse() {
    echo "$ME: refusing to run: $*" >&2
    exit 2
}

# One clear line, then the end of the log that explains it.
fail() {
    local msg=$1 log=${2:-}
    echo "$ME: $msg" >&2
    if [[ -n $log && -s $log ]]; then
        echo "--- last lines of ${log##*/} (TEST_SLURM_KEEP=1 keeps the whole state folder):" >&2
        tail -n 25 "$log" | sed 's/^/    /' >&2
    fi
    exit 3
}

# Alive and not a zombie waiting to be reaped.
alive() {
    local state
    [[ -r /proc/$1/stat ]] || return 1
    state=$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1) || return 1
    [[ -n $state && $state != Z ]]
}

port_open() {
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

# wait_until NAME SECONDS PID LOG CHECK...: poll CHECK until it succeeds; stop
# early if the daemon died.
wait_until() {
    local name=$1 limit=$2 pid=$3 log=$4
    shift 4
    local deadline=$((SECONDS + limit))
    until "$@" >/dev/null 2>&1; do
        if [[ -n $pid ]] && ! alive "$pid"; then
            fail "$name exited during start-up" "$log"
        fi
        if ((SECONDS >= deadline)); then
            fail "$name did not come up within ${limit}s" "$log"
        fi
        sleep 0.5
    done
}

# --- refuse to touch a set-up that is not ours --------------------------------

preflight() {
    local f p comm
    for f in "$ETC_CONF" /etc/munge/munge.key "$MUNGE_SOCKET"; do
        if [[ -e $f || -L $f ]]; then
            refuse "$f already exists and is not ours"
        fi
    done
    for p in /proc/[0-9]*; do
        comm=$(cat "$p/comm" 2>/dev/null) || continue
        case $comm in
        munged | slurmctld | slurmd | slurmdbd | slurmstepd)
            refuse "a $comm process (pid ${p#/proc/}) is already running"
            ;;
        esac
    done
    for p in "${PORTS[@]}"; do
        if port_open "$p"; then
            refuse "port $p on 127.0.0.1 is already in use"
        fi
    done
}

# --- install what is missing -------------------------------------------------

install_packages() {
    local missing=() p had_key=0 made_policy=0
    for p in "${PACKAGES[@]}"; do
        if [[ $(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null) != installed ]]; then
            missing+=("$p")
        fi
    done
    ((${#missing[@]})) || return 0

    echo "$ME: installing ${missing[*]}" >&2
    local t0=$SECONDS
    [[ -e /etc/munge/munge.key ]] && had_key=1
    # Keep the packages' own services from starting during the install.
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        made_policy=1
    fi
    local log=$STATE/log/apt.log apt=(apt-get -o DPkg::Lock::Timeout=600 -q -y)
    if ! { "${apt[@]}" update && DEBIAN_FRONTEND=noninteractive \
        "${apt[@]}" install --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
        ((made_policy)) && rm -f /usr/sbin/policy-rc.d
        fail "apt-get could not install ${missing[*]}" "$log"
    fi
    ((made_policy)) && rm -f /usr/sbin/policy-rc.d
    echo "$ME: installed in $((SECONDS - t0))s" >&2
    # munge's postinst makes a system key; our munged uses its own, and a key
    # left behind would make the next run refuse.
    if ((!had_key)); then
        rm -f /etc/munge/munge.key
    fi
}

# --- configuration -----------------------------------------------------------

write_configs() {
    local node=$1 hw
    # Real resources, so jobs asking for memory or CPUs can be scheduled.
    hw=$(slurmd -C 2>/dev/null | head -n 1 | tr ' ' '\n' |
        grep -E '^(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore|RealMemory)=' |
        tr '\n' ' ') || true
    [[ $hw == *CPUs=* && $hw == *RealMemory=* ]] ||
        fail "slurmd -C did not report this machine's resources"

    cat >"$STATE/etc/slurm.conf" <<EOF
ClusterName=$CLUSTER
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=${PORTS[0]}
SlurmdPort=${PORTS[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$STATE/spool/slurmctld
SlurmdSpoolDir=$STATE/spool/slurmd
SlurmctldPidFile=$STATE/run/slurmctld.pid
SlurmdPidFile=$STATE/run/slurmd.pid
PlugStackConfig=$STATE/etc/plugstack.conf
# No cgroups: they are not usable in every sandbox.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
# Job states go to slurmdbd, where sacct reads them.
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=${PORTS[2]}
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=256
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=$PARTITION Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
    : >"$STATE/etc/plugstack.conf"

    cat >"$STATE/etc/slurmdbd.conf" <<EOF
AuthType=auth/munge
DbdHost=$node
DbdAddr=127.0.0.1
DbdPort=${PORTS[2]}
SlurmUser=root
PidFile=$STATE/run/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=root
StorageLoc=slurm_acct_db
EOF
    # slurmdbd refuses a config that others can read.
    chmod 600 "$STATE/etc/slurmdbd.conf"
}

# --- daemons -----------------------------------------------------------------

# start NAME LOG CMD...: run CMD in the background with the state marker in its
# environment (so strays can be found), and remember its PID. setsid gives it a
# session of its own: a signal that CMD's tools send to their whole process
# group (timeout does) must not reach the daemons.
declare -A PID=()
STARTED=()
start() {
    local name=$1 log=$2
    shift 2
    setsid env TEST_SLURM_STATE="$STATE" "$@" >>"$log" 2>&1 </dev/null &
    PID[$name]=$!
    STARTED+=("$name")
}

munge_ok() {
    munge -n -S "$MUNGE_SOCKET" | unmunge -S "$MUNGE_SOCKET"
}
mariadb_ok() {
    timeout 10 mariadb --no-defaults --socket="$STATE/mysql/mysqld.sock" -u root -e 'SELECT 1'
}
slurmdbd_ok() {
    timeout 10 sacctmgr -n show cluster
}
slurmctld_ok() {
    timeout 10 scontrol ping | grep -q 'is UP'
}
node_idle() {
    [[ $(timeout 10 sinfo -h -n "$1" -o %t) == idle ]]
}

start_cluster() {
    local node=$1
    mkdir -p "$STATE"/{munge,mysql,spool/slurmctld,spool/slurmd,run}

    # munge: own key and seed in the state folder, default socket.
    mungekey --create --keyfile="$STATE/munge/munge.key" >>"$STATE/log/munged.log" 2>&1 ||
        fail "mungekey could not create a key" "$STATE/log/munged.log"
    if [[ ! -d $MUNGE_DIR ]]; then
        mkdir -m 755 "$MUNGE_DIR"
        MADE_MUNGE_DIR=1
    fi
    start munged "$STATE/log/munged.log" munged --foreground \
        --key-file="$STATE/munge/munge.key" --socket="$MUNGE_SOCKET" \
        --pid-file="$STATE/run/munged.pid" --seed-file="$STATE/munge/munged.seed" \
        --log-file="$STATE/log/munged.log"
    wait_until munged 20 "${PID[munged]}" "$STATE/log/munged.log" munge_ok

    # A private MariaDB on a unix socket in the state folder.
    mariadb-install-db --no-defaults --datadir="$STATE/mysql/data" --user=root \
        --skip-test-db >"$STATE/log/mariadb-install.log" 2>&1 ||
        fail "mariadb-install-db failed" "$STATE/log/mariadb-install.log"
    start mariadbd "$STATE/log/mariadbd.log" mariadbd --no-defaults \
        --datadir="$STATE/mysql/data" --socket="$STATE/mysql/mysqld.sock" \
        --pid-file="$STATE/run/mariadbd.pid" --skip-networking --user=root \
        --innodb-buffer-pool-size=1G --innodb-lock-wait-timeout=900
    wait_until mariadbd 60 "${PID[mariadbd]}" "$STATE/log/mariadbd.log" mariadb_ok

    # slurmdbd finds the socket through MYSQL_UNIX_PORT.
    start slurmdbd "$STATE/log/slurmdbd.log" env MYSQL_UNIX_PORT="$STATE/mysql/mysqld.sock" \
        slurmdbd -D
    wait_until slurmdbd 60 "${PID[slurmdbd]}" "$STATE/log/slurmdbd.log" slurmdbd_ok

    # Register before slurmctld starts, so it finds its cluster at once.
    local log=$STATE/log/sacctmgr.log user
    user=$(id -un)
    {
        sacctmgr -i add cluster "$CLUSTER" &&
            sacctmgr -i add account "$ACCOUNT" Cluster="$CLUSTER" \
                Description="CI account" Organization=piperobot &&
            sacctmgr -i add user "$user" Account="$ACCOUNT" DefaultAccount="$ACCOUNT"
    } >"$log" 2>&1 || fail "sacctmgr could not register cluster, account and user" "$log"

    start slurmctld "$STATE/log/slurmctld.log" slurmctld -D -i
    wait_until slurmctld 60 "${PID[slurmctld]}" "$STATE/log/slurmctld.log" slurmctld_ok

    start slurmd "$STATE/log/slurmd.log" slurmd -D -N "$node"
    wait_until "slurmd (node $node idle)" 60 "${PID[slurmd]}" "$STATE/log/slurmd.log" \
        node_idle "$node"
}

# --- teardown ----------------------------------------------------------------

# stop_pid PID [SIGNAL]: ask politely, wait up to 20 s, then kill.
stop_pid() {
    local pid=$1 sig=${2:-TERM} i
    alive "$pid" || return 0
    kill -"$sig" "$pid" 2>/dev/null || return 0
    for ((i = 0; i < 40; i++)); do
        alive "$pid" || break
        sleep 0.5
    done
    alive "$pid" && kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null || true
}

# Processes that carry our marker: job steps and anything CMD left running.
strays() {
    local p
    for p in /proc/[0-9]*; do
        p=${p#/proc/}
        [[ $p == "$$" ]] && continue
        # Processes may vanish or be unreadable while we look.
        if { tr '\0' '\n' <"/proc/$p/environ" | grep -qxF "TEST_SLURM_STATE=$STATE"; } 2>/dev/null; then
            echo "$p"
        fi
    done
}

cleanup() {
    local rc=$? i p
    set +e
    trap - EXIT INT TERM
    # INT is what lets Snakemake cancel its own Slurm jobs on the way out.
    [[ -n ${CMD_PID:-} ]] && stop_pid "$CMD_PID" INT
    if [[ -n ${PID[slurmctld]:-} ]] && alive "${PID[slurmctld]}"; then
        timeout 10 scancel --quiet --full --user="$(id -un)" 2>/dev/null
    fi
    # Stop in reverse start order.
    for ((i = ${#STARTED[@]} - 1; i >= 0; i--)); do
        stop_pid "${PID[${STARTED[i]}]}"
    done
    if [[ -n ${STATE:-} ]]; then
        for p in $(strays); do kill -TERM "$p" 2>/dev/null; done
        sleep 1
        for p in $(strays); do kill -KILL "$p" 2>/dev/null; done
    fi
    # Files outside the state folder: only those we made.
    if [[ -L $ETC_CONF && $(readlink "$ETC_CONF") == "$STATE/etc/slurm.conf" ]]; then
        rm -f "$ETC_CONF"
    fi
    if [[ -n ${PID[munged]:-} ]]; then
        rm -f "$MUNGE_SOCKET" "$MUNGE_SOCKET.lock"
    fi
    if ((MADE_MUNGE_DIR)); then
        rmdir "$MUNGE_DIR" 2>/dev/null
    fi
    if ((MADE_ETC_SLURM)); then
        rmdir /etc/slurm 2>/dev/null
    fi
    if [[ -n ${STATE:-} && -d $STATE ]]; then
        if [[ ${TEST_SLURM_KEEP:-0} == 1 ]]; then
            echo "$ME: state kept in $STATE" >&2
        else
            rm -rf "$STATE"
        fi
    fi
    exit "$rc"
}

# --- main --------------------------------------------------------------------

[[ ${1:-} == run ]] || usage
shift
[[ ${1:-} == -- ]] && shift
(($#)) || usage
[[ $(id -u) == 0 ]] || refuse "it must run as root (it installs packages and writes $ETC_CONF)"

preflight

MADE_MUNGE_DIR=0
MADE_ETC_SLURM=0
CMD_PID=
STATE=$(mktemp -d "${TMPDIR:-/tmp}/slurm-ci.XXXXXX")
# Readable by all, so that job users other than root could read slurm.conf.
chmod 755 "$STATE"
mkdir -p "$STATE"/{etc,log}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

install_packages
# The install may have been slow; check again that nothing appeared meanwhile.
preflight

started_at=$SECONDS
NODE=$(hostname -s)
write_configs "$NODE"
export SLURM_CONF=$STATE/etc/slurm.conf
if [[ ! -d /etc/slurm ]]; then
    mkdir -p /etc/slurm
    MADE_ETC_SLURM=1
fi
ln -s "$SLURM_CONF" "$ETC_CONF"

start_cluster "$NODE"
echo "$ME: cluster $CLUSTER up in $((SECONDS - started_at))s (node $NODE, state in $STATE)" >&2

# CMD runs in the background so that a signal to this script is handled at once
# (bash waits for a foreground command before running a trap). Bash would give a
# background command /dev/null as input and an ignored SIGINT: <&0 and
# --default-signal undo both.
env --default-signal=INT,QUIT TEST_SLURM_STATE="$STATE" TEST_SLURM_ACCOUNT=$ACCOUNT \
    TEST_SLURM_PARTITION=$PARTITION "$@" <&0 &
CMD_PID=$!
rc=0
wait "$CMD_PID" || rc=$?
CMD_PID=
exit "$rc"
