#!/usr/bin/env bash
# Ctrl-C in Octave (ctest octave_sigint): an interactive octave-cli session flies a long hover with a
# function handle; SIGINT once the handle is being called stops the flight within a second, says where
# on stderr, leaves r unassigned (Octave interrupted the caller), and the session goes on: the next
# flight completes. Then the same with the plugin (the poll between samples). Usage:
# sigint_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
. "$src/tests/cli_lib.sh"
tmp=$(mktemp -d); trap 'exec 3>&- 2>/dev/null; [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
mkfifo "$tmp/in"
cd "$tmp"
octave-cli --no-gui -q -i <"$tmp/in" >"$tmp/out" 2>>"$tmp/err" &
pid=$!
exec 3>"$tmp/in"
say() { printf '%s\n' "$1" >&3; }
# wait_for FILE TEXT SECONDS: true once TEXT is in FILE.
wait_for() {
  for _ in $(seq $(($3 * 10))); do grep -qF -- "$2" "$1" && return 0; sleep 0.1; done
  return 1
}
say "addpath('$build/octave'); a = hummingbird_analyze('scenes/hover.yaml');"
say "function u = marked(t, x, a), if t == 1, fputs(stdout, sprintf('flying\n')); fflush(stdout); end, u = a.u_hover - a.Kd * (x - a.x_hover); end"
say "r = hummingbird_fly('scenes/hover.yaml', @(t, x, ref) marked(t, x, a), 3600); disp('returned');"
wait_for "$tmp/out" flying 60 && ok || fail "the handle was never called: $(cat "$tmp/err")"
kill -INT "$pid"
sent=$(date +%s%N)
wait_for "$tmp/err" "hummingbird_fly: " 5 && ok || fail "no notice of the stop on stderr: $(cat "$tmp/err")"
took_ms=$((($(date +%s%N) - sent) / 1000000))
[ "$took_ms" -lt 2000 ] && ok || fail "the flight took $took_ms ms to stop"
grep -q "was interrupted (Ctrl-C) at t = \|stopped on request" "$tmp/err" && ok || fail "the notice does not say Ctrl-C: $(cat "$tmp/err")"
say "printf('exists r: %d\n', exist('r')); s = hummingbird_fly('scenes/hover.yaml'); printf('next: %s %d\n', s.outcome, numel(s.t));"
wait_for "$tmp/out" "next: " 60 && ok || fail "the session did not go on: $(cat "$tmp/out") $(cat "$tmp/err")"
grep -q "exists r: 0" "$tmp/out" && ok || fail "r was assigned: the interrupt did not reach the caller"
grep -q "next: completed 1001" "$tmp/out" && ok || fail "the next flight: $(grep next: "$tmp/out")"
! grep -q returned "$tmp/out" && ok || fail "hummingbird_fly returned as if not interrupted"
# The plugin's flight: Ctrl-C is seen between samples.
: >"$tmp/err"
say "tic; p = hummingbird_fly('scenes/hover.yaml', [], 36000); disp('returned');"
sleep 2
kill -INT "$pid"
wait_for "$tmp/err" "stopped on request" 5 && ok || fail "the plugin's flight did not stop: $(cat "$tmp/err")"
say "printf('after plugin: %d\n', exist('p')); exit(0)"
exec 3>&-
wait "$pid"; rc=$?; pid=
[ "$rc" -eq 0 ] && ok || fail "octave-cli exited with $rc: $(cat "$tmp/err")"
grep -q "after plugin: 0" "$tmp/out" && ok || fail "after the plugin's flight: $(cat "$tmp/out")"
grep -qi "segmentation\|panic\|abort" "$tmp/err" && fail "octave-cli crashed: $(cat "$tmp/err")" || ok
echo "octave_sigint: the handle's flight stopped $took_ms ms after SIGINT; $passes passed, $fails failed"
[ "$fails" -eq 0 ]
