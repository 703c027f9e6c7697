# Shared by the command-line test scripts: counters and the checks they use. Source it after
# setting $tmp (a scratch folder). Each check counts one pass or prints one FAIL line.
fails=0; passes=0
ok()   { passes=$((passes+1)); }
fail() { echo "FAIL: $*"; fails=$((fails+1)); }

# expect_status CODE NAME -- command...: run it, check the exit status, keep stderr in $tmp/err.
expect_status() {
  local code=$1 name=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" -ne "$code" ]; then fail "$name: exit $got, expected $code; stderr: $(cat "$tmp/err")"; return 1; fi
  ok
}
# expect_message NAME TEXT: the last command's stderr contains TEXT.
expect_message() {
  grep -qF -- "$2" "$tmp/err" && ok || fail "$1: stderr lacks '$2': $(cat "$tmp/err")"
}
# expect_no_result NAME DIR: nothing under DIR could pass for a result.
expect_no_result() {
  if [ -e "$2/state.csv" ] || [ -e "$2/summary.json" ]; then fail "$1: left a result in $2"; else ok; fi
}
# tree_sum DIR: a fingerprint of every file under DIR (names and contents).
tree_sum() { (cd "$1" 2>/dev/null && find . -type f -exec md5sum {} + | sort | md5sum); }
# whole_rows NAME CSV: every line has as many fields as the header and the file ends in a newline.
whole_rows() {
  awk -F, 'NR==1{n=NF} NF!=n{exit 1}' "$2" && [ "$(tail -c1 "$2" | od -An -c | tr -d ' ')" = '\n' ] \
    && ok || fail "$1: $2 has a partial row"
}

# The BLAS/LAPACK folders of Debian's two choices, to force one with LD_LIBRARY_PATH (blas, cores).
blas_lib=/usr/lib/$(gcc -print-multiarch)
# blas_path reference|openblas: the LD_LIBRARY_PATH that makes the loader take that BLAS and LAPACK.
blas_path() { case $1 in reference) echo "$blas_lib/blas:$blas_lib/lapack" ;; openblas) echo "$blas_lib/openblas-pthread" ;; esac; }
# blas_dirs_present: both are installed, or a FAIL line saying what installs them.
blas_dirs_present() {
  local d
  for d in "$blas_lib/blas" "$blas_lib/lapack" "$blas_lib/openblas-pthread"; do
    [ -e "$d/libblas.so.3" ] || [ -e "$d/liblapack.so.3" ] ||
      { echo "FAIL: $d has no libblas.so.3 or liblapack.so.3 (scripts/setup.sh --test installs libopenblas0)"; return 1; }
  done
}
