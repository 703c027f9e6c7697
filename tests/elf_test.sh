#!/usr/bin/env bash
# Every ELF file the build makes and `cmake --install` puts in a prefix (the program, the rendering
# module, plugins, test programs): no RUNPATH/RPATH entry that is empty or relative (glibc reads
# both as the working folder; $ORIGIN-relative ones are fine), and, unless the build is a sanitizer
# one (HARDENED=0), Debian's hardening: full RELRO (GNU_RELRO and BIND_NOW), the stack protector and
# fortified libc calls in the program. Usage: elf_test.sh BUILD_DIR SOURCE_DIR HARDENED
set -u
build=$1; src=$2; hardened=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null || fail "cmake --install failed"

# Every ELF file under the build (less CMake's own probes in CMakeFiles/) and the prefix.
is_elf() { [ "$(head -c4 "$1" | od -An -c | tr -d ' ')" = '177ELF' ]; }
files=()
while IFS= read -r f; do is_elf "$f" && files+=("$f"); done < <(
  find "$build" "$tmp/prefix" -type f -not -path '*/CMakeFiles/*' -not -name '*.a' -not -name '*.o')
[ "${#files[@]}" -ge 10 ] && ok || fail "only ${#files[@]} ELF files found"
for want in "$build/hummingbird" "$build/hummingbird_render.so" "$tmp/prefix/bin/hummingbird" \
  "$tmp/prefix/lib/hummingbird/hummingbird_render.so" "$tmp/prefix/lib/hummingbird/plugins/lqr_hover.so"; do
  [ -f "$want" ] && ok || fail "$want is missing (the checks below would not see it)"
done

# runpath FILE: FILE's RUNPATH/RPATH as the dynamic section holds it (":"-joined; nothing when none).
runpath() { readelf -d "$1" 2>/dev/null | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]$/\2/p'; }
# runpath_problem FILE: the bad RUNPATH/RPATH entries of FILE, one per line ("" when none).
runpath_problem() {
  runpath "$1" |
    awk -F: '{ for (i = 1; i <= NF; i++) if ($i == "" || ($i !~ /^\// && $i !~ /^\$ORIGIN(\/|$)/))
                 print "entry " i " of [" $0 "] is " ($i == "" ? "empty" : "relative") }'
}
# The check can fail: an empty entry and a relative one are caught.
printf 'int f(void) { return 1; }\n' >"$tmp/f.c"
cc -shared -fPIC -o "$tmp/padded.so" "$tmp/f.c" -Wl,-rpath,/usr/lib: &&
  [ -n "$(runpath_problem "$tmp/padded.so")" ] && ok || fail "an empty RUNPATH entry is not caught"
cc -shared -fPIC -o "$tmp/rel.so" "$tmp/f.c" -Wl,-rpath,lib &&
  [ -n "$(runpath_problem "$tmp/rel.so")" ] && ok || fail "a relative RUNPATH entry is not caught"
cc -shared -fPIC -o "$tmp/origin.so" "$tmp/f.c" '-Wl,-rpath,$ORIGIN/../lib:/usr/lib' &&
  [ -z "$(runpath_problem "$tmp/origin.so")" ] && ok || fail "an \$ORIGIN RUNPATH entry is refused"
for f in "${files[@]}"; do
  p=$(runpath_problem "$f")
  [ -z "$p" ] && ok || fail "$f: $p"
done

# What an empty entry would do: libraries of the program's names in the working folder, each with a
# constructor that leaves a mark, are never loaded by `hummingbird --version` (built or installed).
mkdir -p "$tmp/wd"
printf '#include <stdio.h>\n__attribute__((constructor)) static void m(void) { FILE* f = fopen("%s", "w"); if (f) fclose(f); }\n' \
  "$tmp/marker" >"$tmp/mark.c"
for lib in $(readelf -d "$build/hummingbird" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
  cc -shared -fPIC -o "$tmp/wd/$lib" "$tmp/mark.c"
done
for prog in "$build/hummingbird" "$tmp/prefix/bin/hummingbird"; do
  rm -f "$tmp/marker"
  env -C "$tmp/wd" "$prog" --version >/dev/null 2>&1
  [ ! -e "$tmp/marker" ] && ok || fail "$prog --version loaded a library from the working folder"
done
cc -shared -fPIC -o "$tmp/mark.so" "$tmp/mark.c"
env -C "$tmp/wd" LD_PRELOAD="$tmp/mark.so" "$build/hummingbird" --version >/dev/null 2>&1
[ -e "$tmp/marker" ] && ok || fail "the working folder's marker library cannot leave its mark"

# No $ORIGIN entry names a folder outside the tree of its file (the build's or the prefix's): one
# beside the build folder may be anyone's (a build in /tmp/build). The check can fail.
escapes() {  # escapes FILE ROOT: the $ORIGIN entries of FILE's RUNPATH that resolve outside ROOT
  local e origin root
  origin=$(dirname "$(realpath "$1")"); root=$(realpath "$2")
  runpath "$1" | tr ':' '\n' |
    while IFS= read -r e; do
      case $e in '$ORIGIN'*) case $(realpath -m "$origin${e#\$ORIGIN}")/ in "$root"/*) ;; *) echo "$e" ;; esac ;; esac
    done
}
for f in "${files[@]}"; do
  case $f in "$tmp/prefix"/*) root=$tmp/prefix ;; *) root=$build ;; esac
  e=$(escapes "$f" "$root")
  [ -z "$e" ] && ok || fail "$f: RUNPATH entry $e names a folder outside $root"
done
cc -shared -fPIC -o "$build/escapes_probe.so" "$tmp/f.c" '-Wl,-rpath,$ORIGIN/../lib' &&
  [ -n "$(escapes "$build/escapes_probe.so" "$build")" ] && ok || fail "an \$ORIGIN entry out of the build tree is not caught"
rm -f "$build/escapes_probe.so"

# Against the cache's Release Simbody (the build's RUNPATH names it), the installed program, Octave
# library and Python module load the copies installed in the prefix, so they run once the cache is
# gone (or unreadable, as root's is to the users of a root install); ldd says which file each name
# resolves to.
if runpath "$build/hummingbird" | grep -q '/hummingbird/simbody-'; then
  for f in "$tmp/prefix/bin/hummingbird" "$tmp/prefix/lib/hummingbird/octave/libhummingbird_octave.so" \
    "$tmp"/prefix/lib/python3*/dist-packages/hummingbird/_hummingbird*.so; do
    [ -f "$f" ] || continue
    got=$(ldd "$f" | awk '/libSimTK/ {print $3}')
    [ "$(printf '%s\n' "$got" | grep -c "^$tmp/prefix/")" -eq 3 ] && ok \
      || fail "$f: Simbody's libraries are not the prefix's: $(printf '%s ' $got)"
  done
  "$tmp/prefix/bin/hummingbird" run "$src/scenes/hover.yaml" --out "$tmp/installed_run" --duration 0.2 \
    --no-frames --no-movie --no-plots --quiet >/dev/null 2>&1 &&
    grep -q '"origin": "Release build by scripts/setup.sh, installed"' "$tmp/installed_run/summary.json" && ok \
    || fail "the installed program does not fly with the installed Simbody (summary.json's origin)"
fi

# Full RELRO: a GNU_RELRO segment and immediate binding (BIND_NOW, or NOW in FLAGS/FLAGS_1).
full_relro() {
  readelf -lW "$1" 2>/dev/null | grep -q GNU_RELRO &&
    readelf -d "$1" 2>/dev/null | grep -qE '\(BIND_NOW\)|\(FLAGS(_1)?\).* NOW'
}
cc -shared -fPIC -o "$tmp/lazy.so" "$tmp/f.c" -Wl,-z,lazy -Wl,-z,norelro &&
  ! full_relro "$tmp/lazy.so" && ok || fail "a lazily bound library passes for full RELRO"
# A symbol the dynamic symbol table imports.
imports() { readelf --dyn-syms -W "$1" 2>/dev/null | awk '$7 == "UND" { print $8 }' | grep -qE "$2"; }
if [ "$hardened" = 1 ]; then
  # Less the Release Simbody's libraries installed with the program: scripts/setup.sh builds them with
  # Simbody's own flags (their RUNPATH is checked above).
  for f in "${files[@]}"; do
    case $(basename "$f") in libSimTK*) continue ;; esac
    full_relro "$f" && ok || fail "$f: not full RELRO (no GNU_RELRO or BIND_NOW)"
  done
  for f in "$build/hummingbird" "$build/hummingbird_render.so" "$build/plugins/lqr_hover.so"; do
    imports "$f" '^__stack_chk_fail(@|$)' && ok || fail "$f: no stack protector (__stack_chk_fail)"
  done
  for f in "$build/hummingbird" "$build/hummingbird_render.so"; do
    imports "$f" '^__[a-z_]+_chk(@|$)' && ok || fail "$f: no fortified libc call (__*_chk)"
  done
  cc -shared -fPIC -fno-stack-protector -O2 -o "$tmp/plain.so" "$tmp/f.c" &&
    ! imports "$tmp/plain.so" '^__stack_chk_fail(@|$)' && ok || fail "the stack protector check cannot fail"
fi

echo "elf: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
