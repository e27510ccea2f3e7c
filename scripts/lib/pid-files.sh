# Sourced by the scripts that start services for the tests (local-slurm.sh,
# local-sshfs.sh): a process is known by the pid file its starter wrote,
# and stopped by that pid only, never by name.
#
#   alive "$dir/slurmd.pid" && say "running"
#   stop_pid "$dir/slurmd.pid" slurmd    # TERM, up to 10 s, then KILL; the pid file goes

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_pid() {  # pidfile what
  local f=$1 what=$2
  if alive "$f"; then
    local pid
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
    say "stopped $what (pid $pid)"
  fi
  rm -f "$f"
}
