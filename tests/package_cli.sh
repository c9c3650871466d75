#!/usr/bin/env bash
# package_cli.sh TAXIS SRC BUILD CASE: the command line a person expects.
#   help       taxis --help and every COMMAND --help exit 0 and list the
#              command's options; the man page renders (man -l) and holds
#              every option of every command (it is made from the same table)
#   version    --version names the git commit and the libraries
#   keys       a misspelt key gets "did you mean" and the section's keys, in
#              a file and with --set; figure.steps past time.steps names the fix
#   reference  --reference: a missing DIR is exit 2 with nothing run; a run
#              folder is taken for its frames/; a reference frame the run
#              does not make fails as missing; the tolerance flags reach the
#              comparison; taxis diff DIR DIR; --update-reference
#   completion the bash completion: sourced in bash, it registers itself for
#              taxis, and completes commands, each command's options (from
#              its --help), scene keys after --set and scene files
set -u
taxis=${1:?taxis}; src=${2:?src}; build=${3:?build}; case_=${4:?case}
work=$build/package-cli/$case_
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 2
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
commands="run info diff figure sweep"

case $case_ in
help)
  "$taxis" --help > top.txt; check "[ $? -eq 0 ]" "taxis --help exits 0"
  for c in $commands; do
    check "grep -q 'taxis $c' top.txt" "taxis --help lists $c"
    "$taxis" $c --help > $c.txt; check "[ $? -eq 0 ]" "taxis $c --help exits 0"
    check "grep -q '^usage: taxis $c' $c.txt" "taxis $c --help has its usage line"
    "$taxis" $c some-arg --help > /dev/null; check "[ $? -eq 0 ]" "taxis $c ARG --help exits 0"
  done
  for o in --out --set --threads --quiet --reference --update-reference --min-psnr --min-ssim \
           --pixel-threshold --max-fraction; do
    check "grep -q -- '^  $o' run.txt" "taxis run --help describes $o"
  done
  check "grep -q -- '^  --max-fraction' diff.txt && grep -q -- '^  --out' diff.txt" "taxis diff --help describes its options"
  check "grep -q -- '^  --caption' figure.txt" "taxis figure --help describes --caption"
  "$taxis" run --bogus scene.yaml 2> bad.txt; rc=$?
  check "[ $rc -eq 2 ] && grep -q 'taxis run --help' bad.txt" "a bad option exits 2 and points at --help"
  man=$build/taxis.1
  check "[ -s '$man' ]" "the build wrote the man page"
  MANWIDTH=100 man --warnings -l "$man" > man.txt 2> man.err; rc=$?
  check "[ $rc -eq 0 ] && ! grep -qi 'warning' man.err" "man -l renders it without warnings"
  for c in $commands; do
    check "grep -q 'taxis $c' man.txt" "the man page has taxis $c"
    # every option of taxis COMMAND --help is in the man page
    for o in $(grep -o '^  --[a-z-]*' $c.txt); do
      check "grep -q -- '$o' man.txt" "the man page has $c's $o"
    done
  done
  check "grep -q 'EXIT STATUS' man.txt" "the man page has EXIT STATUS"
  ;;
version)
  "$taxis" --version > v.txt; check "[ $? -eq 0 ]" "--version exits 0"
  cat v.txt
  check "head -1 v.txt | grep -Eq '^taxis [0-9]+\.[0-9]+\.[0-9]+ \(git [^)]+\)'" "the first line names the version and the git commit"
  if h=$(git -C "$src" describe --always --tags 2> /dev/null); then
    check "head -1 v.txt | grep -q '(git $h'" "the commit is the source's ($h)"
  fi
  for l in GL libavcodec libpng libyaml MPI; do
    check "grep -q '^  $l ' v.txt" "--version gives $l"
  done
  check "grep -q 'Mesa' v.txt" "the GL line names the renderer"
  ;;
keys)
  printf 'agents:\n  cont: 5\n' > typo.yaml
  "$taxis" info typo.yaml > /dev/null 2> e1.txt; rc=$?
  cat e1.txt
  check "[ $rc -eq 2 ]" "a misspelt key exits 2"
  check "grep -q 'typo.yaml:2: agents.cont: unknown key; did you mean .count.?' e1.txt" "file: did you mean count"
  check "grep -q 'agents keys: count, mass, diffusivity' e1.txt" "file: the section's keys are listed"
  "$taxis" info "$src/scenes/default.yaml" --set render.widht=100 > /dev/null 2> e2.txt; rc=$?
  cat e2.txt
  check "[ $rc -eq 2 ] && grep -q -- '--set: render.widht: unknown key; did you mean .width.?' e2.txt" "--set: did you mean width"
  printf 'rendr:\n  width: 5\n' > sec.yaml
  "$taxis" info sec.yaml > /dev/null 2> e3.txt
  check "grep -q 'did you mean .render.?' e3.txt" "a misspelt section: did you mean render"
  printf 'agents:\n  zzzzzz: 5\n' > far.yaml
  "$taxis" info far.yaml > /dev/null 2> e4.txt
  check "! grep -q 'did you mean' e4.txt && grep -q 'agents keys:' e4.txt" "no suggestion for a word far from every key"
  "$taxis" run "$src/scenes/default.yaml" --set time.steps=3 --out r3 > /dev/null 2> e5.txt; rc=$?
  cat e5.txt
  check "[ $rc -eq 2 ] && [ ! -e r3 ]" "figure.steps past time.steps: exit 2, nothing written"
  check "grep -q 'set time.steps to 300 or more, or keep figure.steps within the run (--set figure.steps=0)' e5.txt" "the message names the fix"
  ;;
reference)
  scene=$src/tests/golden/links.yaml
  q="--quiet --threads 1 --set video.enabled=false"
  "$taxis" run "$scene" $q --out base > /dev/null 2>&1
  check "[ -s base/frames/000000.png ]" "a base run"
  ls base/frames
  "$taxis" run "$scene" $q --out r1 --reference nowhere > o1.txt 2>&1; rc=$?
  check "[ $rc -eq 2 ] && [ ! -e r1 ] && grep -q 'nowhere' o1.txt" "a missing reference: exit 2, nothing run"
  mkdir empty
  "$taxis" run "$scene" $q --out r2 --reference empty > /dev/null 2>&1; rc=$?
  check "[ $rc -eq 2 ] && [ ! -e r2 ]" "a reference without frames: exit 2, nothing run"
  "$taxis" run "$scene" $q --out r3 --reference base > o3.txt 2>&1; rc=$?
  cat o3.txt
  check "[ $rc -eq 0 ] && grep -q 'reference base/frames: 4 frames compared, 0 failed, 0 missing' o3.txt" "a run folder is taken for its frames/"
  mkdir extra; cp base/frames/*.png extra/; cp base/frames/000040.png extra/000050.png
  "$taxis" run "$scene" $q --out r4 --reference extra > o4.txt 2>&1; rc=$?
  cat o4.txt
  check "[ $rc -eq 1 ] && grep -q '000050.png: missing' o4.txt && grep -q '1 missing' o4.txt" "a reference frame the run does not make fails as missing"
  "$taxis" run "$scene" $q --out r5 --reference base --set render.particle_radius=0.005 > o5.txt 2>&1; rc=$?
  check "[ $rc -eq 1 ]" "a changed run fails against the reference"
  "$taxis" run "$scene" $q --out r6 --reference base --set render.particle_radius=0.005 \
      --max-fraction 1 --min-psnr 0 --min-ssim 0 > o6.txt 2>&1; rc=$?
  check "[ $rc -eq 0 ]" "the tolerance flags of diff reach run's comparison"
  "$taxis" run "$scene" $q --out r7 --max-fraction 1 > /dev/null 2>&1; rc=$?
  check "[ $rc -eq 2 ] && [ ! -e r7 ]" "a tolerance flag without --reference is exit 2"
  "$taxis" diff base r3 > d1.txt; rc=$?
  cat d1.txt
  check "[ $rc -eq 0 ] && grep -q '4 frames compared, 0 failed, 0 missing' d1.txt && grep -q 'result pass' d1.txt" "taxis diff DIR DIR: one summary, pass"
  "$taxis" diff base/frames r5/frames --out dd > d2.txt; rc=$?
  cat d2.txt
  check "[ $rc -eq 1 ] && grep -q 'FAIL' d2.txt && ls dd/*.diff.png > /dev/null 2>&1" "taxis diff DIR DIR fails on a changed run, diff images in --out"
  "$taxis" diff extra base > d3.txt; rc=$?
  check "[ $rc -eq 1 ] && grep -q '000050 missing in base/frames' d3.txt" "taxis diff DIR DIR: a frame on one side only is missing"
  cp -r extra upd
  "$taxis" run "$scene" $q --out r8 --reference upd --update-reference --set render.particle_radius=0.005 > o8.txt 2>&1; rc=$?
  cat o8.txt
  check "[ $rc -eq 0 ] && [ ! -e upd/000050.png ] && cmp -s upd/000040.png r8/frames/000040.png" "--update-reference writes the run's frames and removes the others"
  "$taxis" run "$scene" $q --out r9 --reference upd --set render.particle_radius=0.005 > /dev/null 2>&1; rc=$?
  check "[ $rc -eq 0 ]" "the updated reference passes"
  "$taxis" run "$scene" $q --out r10 --reference fresh --update-reference > /dev/null 2>&1; rc=$?
  check "[ $rc -eq 0 ] && [ -s fresh/000000.png ]" "--update-reference creates a new reference folder"
  ;;
completion)
  # The bash completion as installed (tools/taxis.bash-completion), sourced
  # in a bash of its own, the build's taxis first on PATH as `taxis`; each
  # completion calls the function `complete -p taxis` names with the words
  # typed so far, as bash does on TAB (the cursor at the end of the line).
  mkdir -p bin && ln -sf "$taxis" bin/taxis && touch scene.yaml notes.txt
  complete_() { # WORDS...: the completions of the last word, one a line
    PATH="$work/bin:$PATH" bash --norc --noprofile -c '
      source "$0" || exit 3
      spec=$(complete -p taxis) || exit 4
      fn=$(echo "$spec" | sed -n "s/.*-F \([^ ]*\) .*/\1/p")
      COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMP_LINE="$*"; COMP_POINT=${#COMP_LINE}
      COMPREPLY=()
      "$fn" taxis "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD-1]}"
      [ ${#COMPREPLY[@]} -eq 0 ] || printf "%s\n" "${COMPREPLY[@]}"' "$src/tools/taxis.bash-completion" "$@"
  }
  spec=$(bash --norc --noprofile -c 'source "$0" && complete -p taxis' "$src/tools/taxis.bash-completion")
  check "[ \"$spec\" = 'complete -F _taxis taxis' ]" "sourcing the completion registers it for taxis ($spec)"
  complete_ taxis ru > c1.txt
  check "[ \"\$(cat c1.txt)\" = run ]" "taxis ru<TAB> gives run ($(echo $(cat c1.txt)))"
  complete_ taxis "" > c2.txt
  check "[ \"\$(echo \$(LC_ALL=C sort c2.txt))\" = '--help --version diff figure info run sweep' ]" "taxis <TAB> gives the commands and --help, --version ($(echo $(cat c2.txt)))"
  complete_ taxis run --th > c3.txt
  check "[ \"\$(cat c3.txt)\" = --threads ]" "taxis run --th<TAB> gives --threads ($(echo $(cat c3.txt)))"
  complete_ taxis diff --max-f > c4.txt
  check "[ \"\$(cat c4.txt)\" = --max-fraction ]" "taxis diff --max-f<TAB> gives --max-fraction (diff's own options)"
  complete_ taxis run --set time.st > c5.txt
  check "[ \"\$(cat c5.txt)\" = time.steps= ]" "taxis run --set time.st<TAB> gives time.steps= (the scene's keys)"
  complete_ taxis run sc > c6.txt
  check "[ \"\$(cat c6.txt)\" = scene.yaml ]" "taxis run sc<TAB> gives the scene file"
  complete_ taxis run no > c7.txt
  check "[ ! -s c7.txt ]" "taxis run no<TAB> offers no file that is not a scene"
  ;;
*) echo "unknown case"; exit 2 ;;
esac
exit $fail
