#!/bin/bash
# A private MariaDB server for the storage tests (docs/storage.md, "Tests"):
# its own data directory, socket and a free port on 127.0.0.1, run as the
# current user, no system service. A test database and a user with a random
# password are created; DIR/env holds what the tests need (the password only
# there, never in the repository).
#
#   mariadb_server.sh start DIR     install a fresh data directory, start, write DIR/env
#   mariadb_server.sh stop DIR      stop the server (SIGTERM, then SIGKILL) and remove DIR
#   mariadb_server.sh kill DIR      SIGKILL the server and wait until it is gone (same data dir kept)
#   mariadb_server.sh restart DIR   start it again on the same data directory and port
set -euo pipefail

cmd=${1:?usage: mariadb_server.sh start|stop|kill|restart DIR}
dir=${2:?usage: mariadb_server.sh start|stop|kill|restart DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
cnf=$dir/my.cnf
pidfile=$dir/mariadbd.pid
sock=$dir/mariadbd.sock
log=$dir/mariadbd.log

die() { echo "mariadb_server.sh: $*" >&2; [ -f "$log" ] && tail -n 20 "$log" >&2; exit 1; }

find_bin() {
  for b in "$@"; do
    command -v "$b" 2>/dev/null && return 0
    [ -x "/usr/sbin/$b" ] && { echo "/usr/sbin/$b"; return 0; }
  done
  die "none of $* found (install mariadb-server: tools/debian-packages.txt)"
}

free_port() {
  perl -MIO::Socket::INET -e \
    'my $s = IO::Socket::INET->new(LocalAddr => "127.0.0.1", LocalPort => 0, Listen => 1, ReuseAddr => 1) or die "$!"; print $s->sockport'
}

client() { "$(find_bin mariadb mysql)" --no-defaults --protocol=socket --socket="$sock" -uroot "$@"; }

wait_ready() {
  local admin
  admin=$(find_bin mariadb-admin mysqladmin)
  for _ in $(seq 1 600); do
    if "$admin" --no-defaults --protocol=socket --socket="$sock" -uroot --connect-timeout=1 ping >/dev/null 2>&1; then
      return 0
    fi
    if [ -f "$pidfile.launcher" ] && ! kill -0 "$(cat "$pidfile.launcher")" 2>/dev/null; then
      die "mariadbd exited during start-up"
    fi
    sleep 0.1
  done
  die "mariadbd did not answer within 60 s"
}

launch() {
  local server
  server=$(find_bin mariadbd mysqld)
  # setsid and closed descriptors: the server outlives this script and holds no pipe of ctest's open.
  setsid "$server" --defaults-file="$cnf" </dev/null >>"$log" 2>&1 &
  echo $! >"$pidfile.launcher"
  wait_ready
}

server_pid() { [ -f "$pidfile.launcher" ] && cat "$pidfile.launcher"; }

wait_gone() {
  local pid=$1
  for _ in $(seq 1 300); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  return 1
}

case $cmd in
  start)
    if pid=$(server_pid) && kill -0 "$pid" 2>/dev/null; then "$0" stop "$dir"; mkdir -p "$dir"; fi
    rm -rf "${dir:?}"/*
    # A private tmpdir: two instances bootstrapping at once (ctest -j starts both fixtures together) would otherwise
    # share /tmp and collide on the bootstrap server's temporary table names.
    mkdir -p "$dir/tmp"
    port=$(free_port)
    runas=$(id -un)
    cat >"$cnf" <<CNF
[mariadbd]
datadir=$dir/data
socket=$sock
pid-file=$pidfile
log-error=$log
port=$port
bind-address=127.0.0.1
user=$runas
tmpdir=$dir/tmp
skip-name-resolve
innodb_buffer_pool_size=64M
innodb_log_file_size=32M
max_connections=200
CNF
    TMPDIR="$dir/tmp" "$(find_bin mariadb-install-db mysql_install_db)" --no-defaults --auth-root-authentication-method=normal \
      --datadir="$dir/data" --user="$runas" --skip-test-db >"$dir/install.log" 2>&1 ||
      { cat "$dir/install.log" >&2; die "mariadb-install-db failed"; }
    launch
    password=$(head -c 18 /dev/urandom | od -An -tx1 | tr -d ' \n')
    client <<SQL || die "creating the test user failed"
CREATE DATABASE aramis_test;
CREATE USER 'aramis_test'@'127.0.0.1' IDENTIFIED BY '$password';
CREATE USER 'aramis_test'@'localhost' IDENTIFIED BY '$password';
GRANT ALL PRIVILEGES ON \`aramis\_t%\`.* TO 'aramis_test'@'127.0.0.1';
GRANT ALL PRIVILEGES ON \`aramis\_t%\`.* TO 'aramis_test'@'localhost';
FLUSH PRIVILEGES;
SQL
    umask 077
    cat >"$dir/env.tmp" <<ENV
ARAMIS_TEST_MARIADB_URL=mysql://aramis_test@127.0.0.1:$port/aramis_test
ARAMIS_TEST_MARIADB_USER=aramis_test
ARAMIS_TEST_MARIADB_PASSWORD=$password
ARAMIS_TEST_MARIADB_HOST=127.0.0.1
ARAMIS_TEST_MARIADB_PORT=$port
ARAMIS_TEST_MARIADB_SOCKET=$sock
ARAMIS_TEST_MARIADB_DIR=$dir
ENV
    mv "$dir/env.tmp" "$dir/env"
    echo "mariadb_server.sh: MariaDB up on 127.0.0.1:$port (data $dir/data)"
    ;;
  stop)
    if pid=$(server_pid) && kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null || true
      wait_gone "$pid" || { kill -KILL "$pid" 2>/dev/null || true; wait_gone "$pid" || true; }
    fi
    rm -rf "${dir:?}"
    echo "mariadb_server.sh: stopped"
    ;;
  kill)
    pid=$(server_pid) || die "no server in $dir"
    kill -KILL "$pid" 2>/dev/null || true
    wait_gone "$pid" || die "mariadbd $pid survived SIGKILL"
    ;;
  restart)
    [ -f "$cnf" ] || die "no server was started in $dir"
    if pid=$(server_pid) && kill -0 "$pid" 2>/dev/null; then die "the server is still running"; fi
    launch
    ;;
  *)
    die "unknown command '$cmd' (start, stop, kill, restart)"
    ;;
esac
