# Part of set_cli_test.sh (sourced; $build, $src, $tmp, $hb set): the bash completion and the man page
# the build generates from the help text (cmake/cli_docs.py), run as bash runs a completion function
# (COMP_WORDS, COMP_CWORD) and rendered as man renders a page.
completion=$build/hummingbird.bash
# completions WORD...: what the completion offers for the last word of `WORD...`, one a line.
completions() {
  bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _hummingbird 2>/dev/null
           printf "%s\n" "${COMPREPLY[@]}"' _ "$completion" "$@"
}
# expect_completions NAME EXPECTED WORD...: the offers, sorted and space-joined, are EXPECTED.
expect_completions() {
  local name=$1 want=$2; shift 2
  local got; got=$(completions "$@" | sort | tr '\n' ' ' | sed 's/ $//')
  [ "$got" = "$want" ] && ok || fail "completion $name: '$*' offers '$got', expected '$want'"
}
[ -f "$completion" ] && ok || fail "the build made no $completion"
bash -c '. "$1"; complete -p hummingbird' _ "$completion" | grep -qx 'complete -F _hummingbird hummingbird' && ok \
  || fail "complete -p hummingbird: $(bash -c '. "$1"; complete -p hummingbird' _ "$completion" 2>&1)"
expect_completions command "run" hummingbird r
expect_completions commands "--help --version analyze compare plot plugins run sweep" hummingbird ''
expect_completions plot_options "--force --help --labels --out" hummingbird plot out/a --
# plot's folders: folders only (no scene files).
mkdir -p "$tmp/comp/run_a" && touch "$tmp/comp/run_b.yaml"
expect_completions plot_folders "$tmp/comp/run_a" hummingbird plot "$tmp/comp/run_"
expect_completions set_keys "initial_state initial_state.o initial_state.theta initial_state.theta_deg initial_state.v initial_state.w" \
  hummingbird run scenes/hover.yaml --set initial_st
expect_completions sweep_set "reference.circle reference.circle.center reference.circle.period reference.circle.phase reference.circle.radius" \
  hummingbird sweep sweeps/tiny.yaml --set reference.ci
expect_completions option "--no-frames" hummingbird run --no-f
expect_completions choices "failures" hummingbird sweep x.yaml --keep f
expect_completions mode "closed-loop replay" hummingbird compare --mode ''
expect_completions analyze_options "--help --json --set" hummingbird analyze --
# Every scene key the completion offers is one the scene reader takes (a --set of it is not refused
# as an unknown key); the keys come from the schema table the readers use.
keys=$("$hb" completion-keys)
[ "$(echo "$keys" | wc -l)" -ge 60 ] && ok || fail "completion-keys lists $(echo "$keys" | wc -l) keys"
"$hb" run "$src/scenes/hover.yaml" --set ground.heigth=1 --out "$tmp/bad" >/dev/null 2>"$tmp/err"
grep -q "did you mean 'height'" "$tmp/err" && ok || fail "ground.heigth: $(cat "$tmp/err")"
echo "$keys" | grep -qx 'ground.height' && ok || fail "completion-keys lacks ground.height"

# The man page: it renders without a warning and holds every subcommand and every option.
page=$build/hummingbird.1
if command -v man >/dev/null; then
  MANWIDTH=100 man -l "$page" >"$tmp/man.txt" 2>"$tmp/man.err" && [ ! -s "$tmp/man.err" ] && ok \
    || fail "man -l $page: $(cat "$tmp/man.err")"
elif command -v groff >/dev/null; then
  groff -man -Tutf8 -ww "$page" >"$tmp/man.txt" 2>"$tmp/man.err" && [ ! -s "$tmp/man.err" ] && ok \
    || fail "groff $page: $(cat "$tmp/man.err")"
else
  grep -q '^\.TH HUMMINGBIRD 1' "$page" && grep -q '^\.SH COMMANDS' "$page" && ok || fail "$page lacks .TH or .SH"
  sed -e 's/\\-/-/g' -e 's/\\f[BIR]//g' "$page" >"$tmp/man.txt"
fi
subs=$("$hb" --help | awk '/^Subcommands:/ {on = 1; next} on && NF {print $1}')
[ "$(echo "$subs" | wc -l)" -eq 6 ] && ok || fail "hummingbird --help lists: $subs"
for sub in $subs; do
  grep -qE "^ +$sub\$" "$tmp/man.txt" && ok || fail "the man page has no section for $sub"
  for opt in $("$hb" "$sub" --help | grep -oE '^  (-[a-z],)?--[a-z-]+' | sed 's/.*,//'); do
    grep -qF -- "$opt" "$tmp/man.txt" && ok || fail "the man page lacks $sub's $opt"
  done
done
grep -qx '  *initial_state.theta_deg' "$tmp/man.txt" && ok || fail "the man page's SCENE KEYS lack initial_state.theta_deg"

# cmake --install puts both where bash-completion and man look.
cmake --install "$build" --prefix "$tmp/inst" >/dev/null 2>"$tmp/err" || fail "cmake --install: $(cat "$tmp/err")"
cmp -s "$tmp/inst/share/bash-completion/completions/hummingbird" "$completion" && ok || fail "the completion is not installed"
cmp -s "$tmp/inst/share/man/man1/hummingbird.1" "$page" && ok || fail "the man page is not installed"
