#!/bin/bash
# selftest.sh - proves that the image checks of tools/check/check_image.py can fail: each bad
# firmware below (a float, a malloc, a printf, a libc call beyond memcpy/memset/memmove, a call
# chain too deep for the start-up's 4 KiB stack, a recursion) must be refused, and a clean one
# accepted. Prints "ok ..." / "FAIL ..." and exits non-zero on a miss.
set -u
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
CC=mipsel-linux-gnu-gcc
ARCH="-march=mips4 -mtune=r7000 -mabi=32 -G0 -fno-pic -mno-abicalls"
fails=0

cat >"$work/start.S" <<'S'
    .set noreorder
    .globl _start
_start:
    jal hal_target_main
    nop
1:  b 1b
    nop
S
cat >"$work/main.c" <<'C'
int fw_entry(int);
void hal_target_main(void);
unsigned char hal_target_stack[4096] __attribute__((aligned(16)));
unsigned char *const hal_target_stack_top_ptr = hal_target_stack + sizeof hal_target_stack;
void hal_target_main(void) { (void)fw_entry(3); }
C
declare -A bad
bad[clean]='int fw_entry(int x) { return x * 3; }'
bad[float]='int fw_entry(int x) { volatile float f = (float)x; return (int)(f * 1.5f); }'
bad[malloc]='void *malloc(unsigned long); int fw_entry(int x) { return malloc((unsigned long)x) != 0; }
void *malloc(unsigned long n) { static char b[64]; return n < 64 ? b : 0; }'
bad[printf]='int printf(const char *, ...); int fw_entry(int x) { return printf("%d", x); }
int printf(const char *f, ...) { return f[0]; }'
bad[strlen]='unsigned long strlen(const char *); int fw_entry(int x) { return (int)strlen("ab") + x; }'
# 3000 bytes of frame: over half of the 4096-byte stack (the check's margin), though it would fit.
bad[deepstack]='int fw_entry(int x) { volatile char big[3000]; big[x] = 1; return big[x / 2]; }'
bad[recursion]='int fw_entry(int x) { volatile int y = x; return y > 1 ? fw_entry(y - 1) + fw_entry(y - 2) : y; }'

for name in clean float malloc printf strlen deepstack recursion; do
  d="$work/$name"; mkdir -p "$d/obj"
  echo "${bad[$name]}" >"$d/fw.c"
  $CC $ARCH -O2 -ffreestanding -fstack-usage -fcallgraph-info=su -c "$d/fw.c" -o "$d/obj/fw.o" 2>/dev/null
  mipsel-linux-gnu-ar rcs "$d/libfw.a" "$d/obj/fw.o"
  $CC $ARCH -c "$work/start.S" -o "$d/start.o"
  $CC $ARCH -O2 -ffreestanding -fstack-usage -fcallgraph-info=su -c "$work/main.c" -o "$d/obj/main.o"
  # the strlen case needs a definition to link; give it one outside the firmware library
  extra=""
  if [ "$name" = strlen ]; then
    echo 'unsigned long strlen(const char *s) { unsigned long n = 0; while (s[n]) n++; return n; }' >"$d/libc.c"
    $CC $ARCH -O2 -ffreestanding -fno-builtin -c "$d/libc.c" -o "$d/libc.o"; extra="$d/libc.o"
  fi
  $CC $ARCH -nostdlib -static -no-pie -Wl,-e,_start "$d/start.o" "$d/obj/main.o" "$d/libfw.a" $extra -lgcc -o "$d/img.elf"
  if python3 tools/check/check_image.py --elf "$d/img.elf" --lib "$d/libfw.a" --objdir "$d/obj" \
       --report "$d/report.txt" >"$d/out.txt" 2>&1; then got=accepted; else got=refused; fi
  want=refused; [ "$name" = clean ] && want=accepted
  if [ "$got" = "$want" ]; then
    echo "ok   image check: $name firmware $got ($(grep -m1 -o 'check FAILED: [^:]*' "$d/out.txt" || echo 'all checks passed'))"
  else
    echo "FAIL image check: $name firmware $got, expected $want"; sed 's/^/    /' "$d/out.txt"; fails=$((fails + 1))
  fi
done
[ "$fails" -eq 0 ] && echo "PASS: image check self-test" || echo "FAIL: image check self-test ($fails)"
exit "$fails"
