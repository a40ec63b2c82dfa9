#!/usr/bin/env python3
"""gen_tables.py - generates the integer tables of firmware/fix/ (printed as C). The firmware
holds them as static const literals; tests/unit/test_fix_*.c hold them to libm. Re-run this and
diff against the sources after changing a table's size or format:
    python3 tools/fixgen/gen_tables.py --check   (exit 1 if any table in firmware/fix/ differs)"""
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

if __name__ == "__main__":
    import glob, sys
    if "--check" in sys.argv:
        src = "".join(open(f).read() for f in sorted(glob.glob("firmware/fix/*.c")))
        norm = lambda s: " ".join(s.split())
        missing = [t.split("[")[0].split()[-1] for t in OUT if norm(t) not in norm(src)]
        print("fixgen: %d tables, %s" % (len(OUT), "all match firmware/fix" if not missing else "differ: " + ", ".join(missing)))
        sys.exit(1 if missing else 0)
    print("\n\n".join(OUT))
