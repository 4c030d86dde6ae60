#!/usr/bin/env bash
# Stops the single-node Slurm cluster of scripts/slurm-up.sh: slurmd,
# slurmctld and its munged, each by the pid file in KNEE_SLURM_DIR (default
# /tmp/knee-slurm), so nothing else on the machine is touched. `--purge`
# also removes that folder (jobs, state, logs, the MUNGE key).
set -euo pipefail

DIR=${KNEE_SLURM_DIR:-/tmp/knee-slurm}
purge=0
case "${1:-}" in
    --purge) purge=1 ;;
    "") ;;
    *) echo "usage: $0 [--purge]" >&2; exit 2 ;;
esac

stop() { # stop PIDFILE NAME
    local pid
    [ -s "$1" ] || return 0
    pid=$(cat "$1")
    if [ -d "/proc/$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ]; then
        echo "slurm-down: stopping $2 ($pid)"
        kill -TERM "$pid" 2>/dev/null || true
        for _ in $(seq 1 100); do
            [ -d "/proc/$pid" ] || break
            sleep 0.1
        done
        if [ -d "/proc/$pid" ]; then
            echo "slurm-down: $2 ($pid) still running after 10 s, killing it"
            kill -KILL "$pid" 2>/dev/null || true
        fi
    fi
    rm -f "$1"
}

stop "$DIR/run/slurmd.pid" slurmd
stop "$DIR/run/slurmctld.pid" slurmctld
stop "$DIR/run/munged.pid" munged
if [ $purge = 1 ]; then
    rm -rf "$DIR"
    echo "slurm-down: removed $DIR"
fi
