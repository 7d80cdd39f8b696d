# interrupt_lib.sh: what the Ctrl-C tests share (sourced). The caller has started the render in
# the background with stdout in stdout.txt and stderr in stderr.txt, its pid in $pid.

fail() {
  echo "FAIL: $*"
  echo "--- stdout:"; cat stdout.txt
  echo "--- stderr:"; cat stderr.txt
  exit 1
}

# Waits up to 120 s for stderr.txt to match the extended regex $1 (the render really working);
# fails, killing the render, if it does not or the render exits first.
wait_for_progress() {
  for ((i = 0; i < 1200; ++i)); do
    grep -Eq "$1" stderr.txt && return 0
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null
  wait "$pid"
  fail "no progress matching '$1' within 120 s (or the render exited early)"
}

# Sends SIGINT and waits up to 60 s for the render to exit; fails unless it exits with 130.
interrupt_and_expect_130() {
  kill -INT "$pid" || fail "the render exited before it was interrupted"
  for ((i = 0; i < 600; ++i)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid"
    wait "$pid"
    fail "still running 60 s after SIGINT"
  fi
  wait "$pid"
  local rc=$?
  [ "$rc" = 130 ] || fail "exit code $rc, expected 130"
}
