# lcm_fw.sed - makes lcm-gen's C output fit the firmware rules (see comm.mk for the why).
# 1. Our own integer-only, allocation-free core instead of <lcm/lcm_coretypes.h>.
s|#include <lcm/lcm_coretypes.h>|#include "comm/comm_lcm_core.h"|
/^#include <stdlib.h>$/d
# 2. No heap: drop _copy (malloc) and _destroy (free), definitions and prototypes.
/^[A-Za-z0-9_]* \*[A-Za-z0-9_]*_copy(const .*)$/,/^}$/d
/^void [A-Za-z0-9_]*_destroy(.*)$/,/^}$/d
/_copy(const .*);$/d
/_destroy(.*);$/d
# 3. No file-level mutable state: the lazily cached fingerprint is recomputed (a few adds).
/^static int __[A-Za-z0-9_]*_hash_computed;$/d
/^static uint64_t __[A-Za-z0-9_]*_hash;$/d
/_get_hash(void)$/,/^}$/{
/hash_computed/d
/^    }$/d
/return __[A-Za-z0-9_]*_hash;$/d
s/^\( *\)__[A-Za-z0-9_]*_hash = \(.*\);$/\1return \2;/
}
# 4. The recursion guard compares a function pointer as void *: ISO C leaves that to the
#    implementation (fine on gcc/clang); silence -Wpedantic for this generated file only.
1i #pragma GCC diagnostic ignored "-Wpedantic"
