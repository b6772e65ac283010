#!/bin/bash
# Acceptance test of the recorder (docs/storage.md): aramis-cli db record-bench at 4 tracks x 1 kHz for
# 60 s against a private MariaDB server that is killed with SIGKILL and
# restarted (same data directory and port) twice during the run. Asserts
# lost == 0, stored == generated == 240000, and counts the rows of the session
# independently with the mariadb client.
#   record_bench_kill_test.sh ARAMIS_CLI mariadb_server.sh SERVER_DIR
set -euo pipefail
cli=${1:?aramis-cli}
server=${2:?mariadb_server.sh}
dir=${3:?server directory}
[ -f "$dir/env" ] || { echo "FAIL: no MariaDB fixture env file $dir/env (run under ctest)" >&2; exit 1; }
# shellcheck disable=SC1091
. "$dir/env"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; echo "--- record-bench stderr:" >&2; cat "$work/err" >&2 || true; exit 1; }

export ARAMIS_DB_PASSWORD=$ARAMIS_TEST_MARIADB_PASSWORD
url="mysql://$ARAMIS_TEST_MARIADB_USER@127.0.0.1:$ARAMIS_TEST_MARIADB_PORT/aramis_test"
"$cli" db record-bench --db "$url" --rate 1000 --tracks 4 --seconds 60 --spool "$work/spool.bin" \
  >"$work/out" 2>"$work/err" &
bench=$!

sleep 10
echo "killing the server (1/2)"; "$server" kill "$dir"
sleep 4
echo "restarting the server (1/2)"; "$server" restart "$dir"
sleep 18
echo "killing the server (2/2)"; "$server" kill "$dir"
sleep 4
echo "restarting the server (2/2)"; "$server" restart "$dir"

rc=0
wait "$bench" || rc=$?
out=$(cat "$work/out")
echo "record-bench: $out (exit $rc)"
field() { sed -n "s/.*\"$1\":\([0-9-]*\).*/\1/p" <<<"$out"; }
generated=$(field generated) stored=$(field stored) lost=$(field lost)
reconnects=$(field reconnects) session=$(field session)
[ "$rc" = 0 ] || fail "record-bench exited $rc"
[ "$generated" = 240000 ] || fail "generated $generated, expected 240000"
[ "$lost" = 0 ] || fail "lost $lost"
[ "$stored" = "$generated" ] || fail "stored $stored != generated $generated"
[ "$reconnects" -ge 2 ] || fail "reconnects $reconnects, expected at least 2 (the server was killed twice)"
grep -q "store lost" "$work/err" || fail "the recorder never noticed the server going away"
grep -q "$ARAMIS_TEST_MARIADB_PASSWORD" "$work/err" "$work/out" && fail "the password appeared in the output"

client=$(command -v mariadb || command -v mysql)
query() {
  MYSQL_PWD=$ARAMIS_TEST_MARIADB_PASSWORD "$client" --no-defaults -h127.0.0.1 -P"$ARAMIS_TEST_MARIADB_PORT" \
    -u"$ARAMIS_TEST_MARIADB_USER" -N -B -e "$1" aramis_test
}
rows=$(query "SELECT COUNT(*) FROM samples WHERE session_id = $session")
[ "$rows" = 240000 ] || fail "the database holds $rows samples of session $session, expected 240000"
# Exactly once and complete: per track, seq runs 0..59999 without a gap (the key forbids duplicates).
per_track=$(query "SELECT CONCAT(track, ':', COUNT(*), ':', MIN(seq), ':', MAX(seq)) FROM samples WHERE session_id = $session GROUP BY track ORDER BY track" | tr '\n' ' ')
[ "$per_track" = "1:60000:0:59999 2:60000:0:59999 3:60000:0:59999 4:60000:0:59999 " ] ||
  fail "per-track counts and seq ranges: $per_track"
ended=$(query "SELECT ended_at IS NOT NULL FROM sessions WHERE id = $session")
[ "$ended" = 1 ] || fail "the session was not ended"
[ ! -e "$work/spool.bin" ] || fail "the spool file was left behind"
echo "PASS: $rows samples stored exactly once across two server kills ($reconnects reconnects)"
