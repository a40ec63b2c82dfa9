#!/usr/bin/env python3
"""gen_tables.py - generates the integer tables of firmware/fix/ and firmware/rt/ (printed as C). The firmware
holds them as static const literals; tests/unit/test_fix_*.c hold them to libm. Re-run this and
diff against the sources after changing a table's size or format:
    python3 tools/fixgen/gen_tables.py --check   (exit 1 if any table in firmware/fix/, rt/ differs;
                                                  make test runs it)"""
import math
from statistics import NormalDist
def rnd(x):  # ties away from zero
    return int(math.floor(abs(x)+0.5))*(1 if x>=0 else -1)
def emit(name, ctype, vals, per=8):
    out=["static const %s %s[%d] = {" % (ctype, name, len(vals))]
    for i in range(0,len(vals),per):
        out.append("    " + ", ".join(str(v) for v in vals[i:i+per]) + ",")
    out.append("};")
    return "\n".join(out)
OUT = []
Q30=1<<30
OUT.append(emit("fix_sin_coarse_q30","int32_t",[rnd(math.sin(2*math.pi*i/1024)*Q30) for i in range(257)],6))
OUT.append(emit("fix_sin_fine_q30","int32_t",[rnd(math.sin(2*math.pi*k/65536)*Q30) for k in range(64)],6))
OUT.append(emit("fix_cos_fine_q30","int32_t",[rnd(math.cos(2*math.pi*k/65536)*Q30) for k in range(64)],6))
OUT.append(emit("fix_atan_bam8","int32_t",[rnd(math.atan(i/256)*65536/(2*math.pi)*256) for i in range(257)],8))
OUT.append(emit("fix_exp2_neg_q30","int32_t",[rnd(2**(-i/256)*Q30) for i in range(256)],6))
nd=NormalDist()
g=[]
for idx in range(513):
    e,j=divmod(idx,16)
    q=2.0**(e-33)*(1+j/16)
    g.append(rnd(-nd.inv_cdf(q)*65536) if q<0.5 else 0)
OUT.append(emit("fix_gauss_icdf_q16","int32_t",g,8))

# Ziggurat of the normal's right half (Marsaglia and Tsang 2000, "The ziggurat method for
# generating random variables", J. Stat. Softw. 5(8)): 128 layers of area v, base layer's edge r,
# their recurrence x_(i-1) = f^-1(f(x_i) + v / x_i), f(x) = exp(-x^2/2). Layer i (1..127) has
# right edge x_i (x_127 = r); layer 0 is the base strip, pseudo-width v / f(r), with the tail.
#   fix_zig_w[i] = x_i * 2^24 (layer 0: v / f(r)): x = m * w >> 32 for a 24-bit m is Q16
#   fix_zig_k[i] = 2^24 x_(i-1) / x_i (layer 0: 2^24 r f(r) / v; layer 1: 0): m below it is
#                  inside the layer's inner rectangle
#   fix_zig_f[i] = f(x_i) * 2^16 (layer 0: f(0) = 1)
ZR, ZV = 3.442619855899, 9.91256303526217e-3
zx = [0.0] * 128
zx[127] = ZR
for i in range(127, 1, -1):
    zx[i - 1] = math.sqrt(-2.0 * math.log(ZV / zx[i] + math.exp(-0.5 * zx[i] ** 2)))
zq = ZV / math.exp(-0.5 * ZR * ZR)
zw = [rnd(zq * 2**24)] + [rnd(zx[i] * 2**24) for i in range(1, 128)]
zk = [int(math.floor(ZR / zq * 2**24)), 0] + [int(math.floor(zx[i - 1] / zx[i] * 2**24)) for i in range(2, 128)]
zf = [65536] + [rnd(math.exp(-0.5 * zx[i] ** 2) * 65536) for i in range(1, 128)]
OUT.append(emit("fix_zig_w", "uint32_t", zw, 6))
OUT.append(emit("fix_zig_k", "uint32_t", zk, 6))
OUT.append(emit("fix_zig_f", "uint32_t", zf, 8))
ZIG_TAIL_K = rnd(NormalDist().cdf(-ZR) * 2**32)  # tail mass above r, in draws of 2^-32

# rt.c's reciprocals of a divisor's top half v (2^15 <= v < 2^16), from below: for v >> 6 ==
# i + 512 the largest v of the interval, 64 (i + 513) - 1, so r0 = 2^16 + tab[i] <= 2^32 / v.
OUT.append(emit("rt_recip_tab", "uint16_t", [(2**32 // (64 * (i + 513) - 1)) - 2**16 for i in range(512)], 16))

if __name__ == "__main__":
    import glob, sys
    if "--check" in sys.argv:
        src = "".join(open(f).read() for f in sorted(glob.glob("firmware/fix/*.c") + glob.glob("firmware/rt/*.c")))
        norm = lambda s: " ".join(s.split())
        missing = [t.split("[")[0].split()[-1] for t in OUT if norm(t) not in norm(src)]
        print("fixgen: %d tables, %s" % (len(OUT), "all match firmware/fix and rt" if not missing else "differ: " + ", ".join(missing)))
        sys.exit(1 if missing else 0)
    print("\n\n".join(OUT))
    print("#define FIX_ZIG_TAIL_K %du" % ZIG_TAIL_K)
