#!/usr/bin/env bash
# A folder mounted with sshfs (FUSE over SFTP), for trying a Furrow cache on
# a filesystem that behaves like a remote one, on this machine:
#
#   scripts/local-sshfs.sh start          # prints the mount point: /tmp/furrow-sshfs/mnt1
#   scripts/local-sshfs.sh start mnt2     # a second mount of the same folder: a second client
#   furrow run graphs/examples/tour.yaml --cache /tmp/furrow-sshfs/mnt1/cache
#   scripts/local-sshfs.sh stop           # unmounts them all, stops what start started
#
# No ssh daemon, key or port: sshfs speaks SFTP to OpenSSH's sftp-server
# through two fifos (sshfs -o passive), the server and protocol an sshfs
# mount of another machine uses. Everything (the served folder export/, the
# mount points, the fifos, logs and pid files) lives in $FURROW_SSHFS_DIR
# (default /tmp/furrow-sshfs). `stop` stops exactly the processes `start`
# started, by the pids it recorded; nothing is stopped by name.
#
# Locks: each mount is a FUSE client whose kernel keeps flocks to itself.
# Processes on one mount see each other's locks (one client of a network
# filesystem); two mounts of one folder, like two machines on sshfs or NFS
# without its lock manager, do not (docs/cluster.md says what that costs).
set -euo pipefail
dir=${FURROW_SSHFS_DIR:-/tmp/furrow-sshfs}
server=/usr/lib/openssh/sftp-server

say() { echo "local-sshfs: $*" >&2; }
# shellcheck source=lib/pid-files.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib/pid-files.sh"
mounted() { findmnt -n -t fuse.sshfs --mountpoint "$1" > /dev/null 2>&1; }
valid_name() { [[ $1 =~ ^[A-Za-z0-9_]+$ ]] || { say "a mount's name is letters, digits and _: '$1'"; exit 2; }; }

need_packages() {
  local missing=()
  for p in sshfs openssh-sftp-server fuse3; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    say "missing Debian packages: ${missing[*]} (make deps installs them: deps/debian-packages.txt)"
    exit 3
  fi
  if [ ! -c /dev/fuse ]; then
    say "no /dev/fuse: this kernel or container has no FUSE (a container needs --device /dev/fuse)"
    exit 3
  fi
}

start() {  # mount name
  local name=$1 mnt="$dir/$1"
  need_packages
  mkdir -p "$dir/export" "$mnt"
  if alive "$dir/$name.sshfs.pid" && mounted "$mnt"; then
    say "already mounted: $mnt"
    echo "$mnt"
    return 0
  fi
  rm -f "$dir/$name.to" "$dir/$name.from"
  mkfifo "$dir/$name.to" "$dir/$name.from"
  # The order of the redirections matters: each open of a fifo waits for
  # its other end, so both processes open `to` first, then `from`.
  "$server" -e -l INFO < "$dir/$name.to" > "$dir/$name.from" 2> "$dir/$name.server.log" &
  echo $! > "$dir/$name.server.pid"
  sshfs -f -o passive -o "fsname=furrow-sshfs:$name" ":$dir/export" "$mnt" 2> "$dir/$name.sshfs.log" > "$dir/$name.to" < "$dir/$name.from" &
  echo $! > "$dir/$name.sshfs.pid"
  for _ in $(seq 1 100); do
    if mounted "$mnt"; then
      say "up: $dir/export mounted at $mnt by sshfs (pid $(cat "$dir/$name.sshfs.pid")) over sftp-server (pid $(cat "$dir/$name.server.pid"))"
      echo "$mnt"
      return 0
    fi
    alive "$dir/$name.sshfs.pid" || break
    sleep 0.1
  done
  say "the mount did not come up; see $dir/$name.sshfs.log:"
  tail -5 "$dir/$name.sshfs.log" >&2 || true
  stop_mount "$name"
  exit 1
}

stop_mount() {  # mount name
  local name=$1 mnt="$dir/$1"
  if mounted "$mnt"; then
    # Lazily where a process still has a file open there: it goes once they close.
    fusermount3 -u "$mnt" 2>/dev/null || fusermount3 -u -z "$mnt" 2>/dev/null || true
  fi
  stop_pid "$dir/$name.sshfs.pid" "sshfs $name"
  stop_pid "$dir/$name.server.pid" "sftp-server $name"
  rm -f "$dir/$name.to" "$dir/$name.from"
}

stop() {
  local f
  for f in "$dir"/*.sshfs.pid "$dir"/*.server.pid; do
    [ -e "$f" ] || continue
    f=$(basename "$f")
    stop_mount "${f%%.*}"
  done
}

status() {
  local f name up=1
  for f in "$dir"/*.sshfs.pid; do
    [ -e "$f" ] || continue
    name=$(basename "${f%%.*}")
    if alive "$f" && mounted "$dir/$name"; then echo "$name: $dir/$name (sshfs pid $(cat "$f"))"; up=0; else echo "$name: not mounted"; fi
  done
  return $up
}

case "${1:-}" in
  start) valid_name "${2:-mnt1}"; start "${2:-mnt1}" ;;
  stop) if [ -n "${2:-}" ]; then valid_name "$2"; stop_mount "$2"; else stop; fi ;;
  status) status ;;
  *) echo "usage: $0 start [NAME]|stop [NAME]|status  (mounts at \$FURROW_SSHFS_DIR/NAME, default /tmp/furrow-sshfs/mnt1)" >&2; exit 2 ;;
esac
