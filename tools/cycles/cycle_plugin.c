/*
 * cycle_plugin.c - exact guest instruction counter plus an ERS-7 cache model, as a QEMU TCG
 * plugin (API version 1) for qemu-mipsel (linux-user).
 *
 *   env -i qemu-mipsel -seed 1 -plugin build/cycles/cycle_plugin.so,out=FILE[,cache=off] PROG ARGS
 *
 * Counts (printed at exit, one "key=value" per line, to FILE or, without out=, through
 * qemu_plugin_outs, i.e. stderr):
 *   insns      guest instructions executed (inline add on every instruction, so an annulled
 *              branch-likely delay slot, which qemu skips, is not counted)
 *   ifetch     L1I line look-ups (one per run of consecutive instructions in one 32-byte line)
 *   l1i_miss   L1 instruction cache misses
 *   loads, stores   guest data accesses (one per load/store instruction executed)
 *   l1d_miss   L1 data cache misses (loads and stores; write-allocate)
 *   l1d_wb     dirty L1D lines written back into L2
 *   l2_miss    demand misses of the unified L2 (L1I and L1D refills that go to SDRAM)
 *   l2_wb      dirty L2 lines written back to SDRAM
 * With profile=FILE, also each executed instruction's guest address and execution count, one
 * "0xADDR COUNT" line per instruction (tools/cycles/profile.py folds them into functions).
 * With misses=FILE, each instruction's L1 misses (its fetch and its data access, I and D
 * together) and the L2 misses among them, one "0xADDR L1 L2" line per instruction that missed
 * (profile.py --misses). The totals are the same with or without it.
 *
 * Cache model (RM7000 as on the ERS-7, see tests/bench/README.md):
 *   L1I 16 KB 4-way, L1D 16 KB 4-way, unified L2 256 KB 4-way, 32-byte lines, true LRU.
 *   Write-back, write-allocate at both levels (the RM7000's usual "write-back" page attribute:
 *   a store miss first brings the line in). Non-inclusive: an L2 eviction does not touch L1
 *   (the RM7000 allows lines in L1 that are not in L2). An L1D dirty victim is written into
 *   L2 (allocating there without a memory read, since the whole line is written).
 *   Caches are indexed by guest virtual address (linux-user has no physical addresses); the L1s
 *   are 4 KB per way, so the virtual index equals the physical one there; for L2 it is an
 *   approximation (page colouring). Caches start empty (cold) at program start.
 *   An instruction fetch that hits the line just fetched cannot change LRU state, so one look-up
 *   per run of instructions within a line is exactly equivalent to one per instruction.
 *
 * Single vCPU assumed (bench programs are single-threaded); counters are plain uint64_t.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_api.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

#define LINE_SHIFT 5u /* 32-byte lines */
#define WAYS 4u

typedef struct {
    uint32_t sets;  /* power of two */
    uint64_t *tag;  /* sets * WAYS, line address + 1 (0 = invalid), index 0 = most recent */
    uint8_t *dirty; /* parallel to tag */
} cache_t;

static struct {
    uint64_t insns, divs, ifetch, l1i_miss, loads, stores, l1d_miss, l1d_wb, l2_miss, l2_wb;
} st;

static cache_t l1i, l1d, l2;
static int cache_on = 1;
static char *out_path;
static char *profile_path;
static char *misses_path;

/* Profile: one counter per guest instruction address, open addressing. Entries never move,
 * since the inline adds keep pointers to them. */
#define PROF_SLOTS (1u << 20)
typedef struct {
    uint64_t vaddr_plus1; /* 0 = empty */
    uint64_t count;
} prof_slot_t;
static prof_slot_t *prof;

static uint64_t *prof_counter(uint64_t vaddr)
{
    uint64_t h = (vaddr >> 2) * 0x9E3779B97F4A7C15ull;
    for (uint32_t i = 0; i < PROF_SLOTS; i++) {
        prof_slot_t *s = &prof[(h + i) & (PROF_SLOTS - 1u)];
        if (s->vaddr_plus1 == vaddr + 1 || s->vaddr_plus1 == 0) {
            s->vaddr_plus1 = vaddr + 1;
            return &s->count;
        }
    }
    fprintf(stderr, "cycle_plugin: profile table full\n");
    abort();
}

/* Misses by instruction (misses=FILE): the L1 and L2 misses of each instruction's own fetch
 * and data accesses, so that profile.py can say which function's memory costs the cycles. */
typedef struct {
    uint64_t vaddr_plus1; /* 0 = empty */
    uint64_t l1, l2;
} miss_slot_t;
static miss_slot_t *miss_tab;
static miss_slot_t *miss_cur; /* the instruction whose access is being modelled, or NULL */

static miss_slot_t *miss_slot(uint64_t vaddr)
{
    uint64_t h = (vaddr >> 2) * 0x9E3779B97F4A7C15ull;
    for (uint32_t i = 0; i < PROF_SLOTS; i++) {
        miss_slot_t *s = &miss_tab[(h + i) & (PROF_SLOTS - 1u)];
        if (s->vaddr_plus1 == vaddr + 1 || s->vaddr_plus1 == 0) {
            s->vaddr_plus1 = vaddr + 1;
            return s;
        }
    }
    fprintf(stderr, "cycle_plugin: misses table full\n");
    abort();
}

/* An instruction fetch's user data when misses are attributed: its line and its slot. */
typedef struct {
    uint64_t line;
    miss_slot_t *slot;
} fetch_ud_t;

static void cache_init(cache_t *c, uint32_t bytes)
{
    c->sets = bytes >> LINE_SHIFT >> 2; /* / 32 / WAYS */
    c->tag = calloc((size_t)c->sets * WAYS, sizeof *c->tag);
    c->dirty = calloc((size_t)c->sets * WAYS, 1);
    if (!c->tag || !c->dirty) {
        abort();
    }
}

/*
 * Look up `line` in c. On a hit, moves it to MRU, ORs `write` into its dirty bit, returns 1.
 * On a miss, installs it at MRU with dirty = write, evicting the LRU way; if the victim was
 * valid and dirty, *victim = its line address and *victim_dirty = 1. Returns 0.
 */
static int cache_access(cache_t *c, uint64_t line, int write, uint64_t *victim, int *victim_dirty)
{
    uint64_t *t = &c->tag[(line & (c->sets - 1)) * WAYS];
    uint8_t *d = &c->dirty[(line & (c->sets - 1)) * WAYS];
    uint64_t key = line + 1;
    unsigned w;
    *victim_dirty = 0;
    for (w = 0; w < WAYS; w++) {
        if (t[w] == key) {
            uint8_t dw = (uint8_t)(d[w] | (write != 0));
            for (; w > 0; w--) {
                t[w] = t[w - 1];
                d[w] = d[w - 1];
            }
            t[0] = key;
            d[0] = dw;
            return 1;
        }
    }
    if (t[WAYS - 1] != 0 && d[WAYS - 1]) {
        *victim = t[WAYS - 1] - 1;
        *victim_dirty = 1;
    }
    for (w = WAYS - 1; w > 0; w--) {
        t[w] = t[w - 1];
        d[w] = d[w - 1];
    }
    t[0] = key;
    d[0] = (uint8_t)(write != 0);
    return 0;
}

/* Demand read of a line into an L1 (refill). */
static void l2_read(uint64_t line)
{
    uint64_t v;
    int vd;
    if (!cache_access(&l2, line, 0, &v, &vd)) {
        st.l2_miss++;
        if (miss_cur != NULL) {
            miss_cur->l2++;
        }
    }
    if (vd) {
        st.l2_wb++;
    }
}

/* Dirty L1D victim written into L2 (allocate without a memory read). */
static void l2_write_back(uint64_t line)
{
    uint64_t v;
    int vd;
    (void)cache_access(&l2, line, 1, &v, &vd);
    if (vd) {
        st.l2_wb++;
    }
}

static void ifetch_line(uint64_t line)
{
    uint64_t v;
    int vd;
    st.ifetch++;
    if (!cache_access(&l1i, line, 0, &v, &vd)) {
        st.l1i_miss++;
        if (miss_cur != NULL) {
            miss_cur->l1++;
        }
        l2_read(line);
    }
}

static void data_line(uint64_t line, int store)
{
    uint64_t v;
    int vd;
    if (!cache_access(&l1d, line, store, &v, &vd)) {
        st.l1d_miss++;
        if (miss_cur != NULL) {
            miss_cur->l1++;
        }
        l2_read(line);
    }
    if (vd) {
        st.l1d_wb++;
        l2_write_back(v);
    }
}

static void on_ifetch(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    ifetch_line((uint64_t)(uintptr_t)udata);
}

static void on_ifetch_attr(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    const fetch_ud_t *u = udata;
    miss_cur = u->slot;
    ifetch_line(u->line);
    miss_cur = NULL;
}

static void on_mem(unsigned int vcpu, qemu_plugin_meminfo_t info, uint64_t vaddr, void *udata)
{
    (void)vcpu;
    miss_cur = udata; /* NULL unless misses are attributed */
    int store = qemu_plugin_mem_is_store(info);
    uint64_t size = 1ull << qemu_plugin_mem_size_shift(info);
    uint64_t first = vaddr >> LINE_SHIFT;
    uint64_t last = (vaddr + size - 1) >> LINE_SHIFT;
    if (store) {
        st.stores++;
    } else {
        st.loads++;
    }
    data_line(first, store);
    if (last != first) { /* cannot happen for aligned MIPS accesses; handled anyway */
        data_line(last, store);
    }
    miss_cur = NULL;
}

static void register_fetch(struct qemu_plugin_insn *insn, uint64_t line)
{
    if (miss_tab == NULL) {
        qemu_plugin_register_vcpu_insn_exec_cb(insn, on_ifetch, QEMU_PLUGIN_CB_NO_REGS, (void *)(uintptr_t)line);
        return;
    }
    fetch_ud_t *u = malloc(sizeof *u); /* one per translation, kept: the callback holds it */
    if (u == NULL) {
        abort();
    }
    u->line = line;
    u->slot = miss_slot(qemu_plugin_insn_vaddr(insn));
    qemu_plugin_register_vcpu_insn_exec_cb(insn, on_ifetch_attr, QEMU_PLUGIN_CB_NO_REGS, u);
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    uint64_t prev_line = UINT64_MAX;
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &st.insns, 1);
        if (prof != NULL) {
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                       prof_counter(qemu_plugin_insn_vaddr(insn)), 1);
        }
        /* Integer divides are counted apart: the R7000 takes tens of cycles for one, where the
         * instruction count charges one. SPECIAL (opcode 0) with function DIV 0x1a / DIVU 0x1b. */
        if (qemu_plugin_insn_size(insn) == 4) {
            uint32_t w;
            memcpy(&w, qemu_plugin_insn_data(insn), 4);
            if ((w >> 26) == 0 && ((w & 0x3f) == 0x1a || (w & 0x3f) == 0x1b)) {
                qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &st.divs, 1);
            }
        }
        if (!cache_on) {
            continue;
        }
        uint64_t va = qemu_plugin_insn_vaddr(insn);
        uint64_t line = va >> LINE_SHIFT;
        uint64_t last = (va + qemu_plugin_insn_size(insn) - 1) >> LINE_SHIFT;
        if (line != prev_line) {
            register_fetch(insn, line);
        }
        if (last != line) { /* never for 4-byte MIPS instructions */
            register_fetch(insn, last);
        }
        prev_line = last;
        qemu_plugin_register_vcpu_mem_cb(insn, on_mem, QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_MEM_RW,
                                         miss_tab != NULL ? miss_slot(va) : NULL);
    }
}

static void on_atexit(qemu_plugin_id_t id, void *udata)
{
    (void)id;
    (void)udata;
    if (prof != NULL) {
        FILE *f = fopen(profile_path, "w");
        if (f == NULL) {
            qemu_plugin_outs("cycle_plugin: cannot open profile= file\n");
        } else {
            for (uint32_t i = 0; i < PROF_SLOTS; i++) {
                if (prof[i].vaddr_plus1 != 0 && prof[i].count != 0) {
                    fprintf(f, "0x%" PRIx64 " %" PRIu64 "\n", prof[i].vaddr_plus1 - 1, prof[i].count);
                }
            }
            fclose(f);
        }
    }
    if (miss_tab != NULL) {
        FILE *f = fopen(misses_path, "w");
        if (f == NULL) {
            qemu_plugin_outs("cycle_plugin: cannot open misses= file\n");
        } else {
            for (uint32_t i = 0; i < PROF_SLOTS; i++) {
                if (miss_tab[i].vaddr_plus1 != 0 && (miss_tab[i].l1 | miss_tab[i].l2) != 0) {
                    fprintf(f, "0x%" PRIx64 " %" PRIu64 " %" PRIu64 "\n", miss_tab[i].vaddr_plus1 - 1, miss_tab[i].l1,
                            miss_tab[i].l2);
                }
            }
            fclose(f);
        }
    }
    char buf[512];
    snprintf(buf, sizeof buf,
             "insns=%" PRIu64 "\ndivs=%" PRIu64 "\nifetch=%" PRIu64 "\nl1i_miss=%" PRIu64 "\nloads=%" PRIu64
             "\nstores=%" PRIu64 "\nl1d_miss=%" PRIu64 "\nl1d_wb=%" PRIu64 "\nl2_miss=%" PRIu64 "\nl2_wb=%" PRIu64
             "\ncache=%s\n",
             st.insns, st.divs, st.ifetch, st.l1i_miss, st.loads, st.stores, st.l1d_miss, st.l1d_wb, st.l2_miss,
             st.l2_wb, cache_on ? "on" : "off");
    if (out_path) {
        FILE *f = fopen(out_path, "w");
        if (f) {
            fputs(buf, f);
            fclose(f);
            return;
        }
        qemu_plugin_outs("cycle_plugin: cannot open out= file, writing here\n");
    }
    qemu_plugin_outs(buf);
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "cache=off") == 0) {
            cache_on = 0;
        } else if (strcmp(a, "cache=on") == 0) {
            cache_on = 1;
        } else if (strncmp(a, "out=", 4) == 0 && a[4] != '\0') {
            out_path = strdup(a + 4);
        } else if (strncmp(a, "profile=", 8) == 0 && a[8] != '\0') {
            profile_path = strdup(a + 8);
            prof = calloc(PROF_SLOTS, sizeof *prof);
            if (prof == NULL) {
                abort();
            }
        } else if (strncmp(a, "misses=", 7) == 0 && a[7] != '\0') {
            misses_path = strdup(a + 7);
            miss_tab = calloc(PROF_SLOTS, sizeof *miss_tab);
            if (miss_tab == NULL) {
                abort();
            }
        } else {
            fprintf(stderr,
                    "cycle_plugin: unknown argument '%s' (want out=FILE, cache=on|off, profile=FILE, misses=FILE)\n",
                    a);
            return 1;
        }
    }
    cache_init(&l1i, 16u * 1024u);
    cache_init(&l1d, 16u * 1024u);
    cache_init(&l2, 256u * 1024u);
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
    qemu_plugin_register_atexit_cb(id, on_atexit, NULL);
    return 0;
}
