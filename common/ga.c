/* ga.c - genetic algorithm with re-evaluation; see ga.h. */
#include "ga.h"

#include <math.h>
#include <string.h>

uint64_t ga_splitmix(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double unit(uint64_t *s) { return (double)(ga_splitmix(s) >> 11) * (1.0 / 9007199254740992.0); }

/* standard normal by Box-Muller (one value per call; deterministic) */
static double gauss(uint64_t *s)
{
    double u1 = unit(s), u2 = unit(s);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

static int below(uint64_t *s, int n) { return (int)(ga_splitmix(s) % (uint64_t)n); }

static double clamp01(double v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

void ga_default_params(ga_params_t *p, int genes)
{
    p->pop = 30;
    p->genes = genes;
    p->elite = 3;
    p->tournament = 3;
    p->p_cross = 0.8;
    p->blx_alpha = 0.3;
    p->p_mut = 0.15;
    p->sigma = 0.08;
    p->trials_new = 2;
    p->trials_reeval = 1;
}

bool ga_params_valid(const ga_params_t *p)
{
    return p != NULL && p->pop >= 2 && p->pop <= GA_MAX_POP && p->genes >= 1 && p->genes <= GA_MAX_GENES &&
           p->elite >= 0 && p->elite < p->pop && p->tournament >= 1 && p->tournament <= p->pop && p->p_cross >= 0 &&
           p->p_cross <= 1 && p->p_mut >= 0 && p->p_mut <= 1 && p->sigma >= 0 && p->blx_alpha >= 0 &&
           p->trials_new >= 1 && p->trials_reeval >= 0 && p->pop * (p->trials_new + p->trials_reeval) <= GA_MAX_JOBS;
}

ga_status_t ga_init(ga_t *ga, const ga_params_t *p, uint64_t seed, const double *seed_genes)
{
    if (ga == NULL || !ga_params_valid(p)) {
        return GA_ERR_ARG;
    }
    memset(ga, 0, sizeof(*ga));
    ga->params = *p;
    ga->seed = seed;
    ga->rng = seed ^ 0x6a09e667f3bcc909ull;
    for (int i = 0; i < p->pop; i++) {
        for (int k = 0; k < p->genes; k++) {
            ga->ind[i].g[k] = unit(&ga->rng);
        }
        ga->ind[i].want = p->trials_new;
    }
    if (seed_genes != NULL) {
        for (int k = 0; k < p->genes; k++) {
            ga->ind[0].g[k] = clamp01(seed_genes[k]);
        }
    }
    return GA_OK;
}

double ga_mean_fitness(const ga_ind_t *ind) { return ind->n_eval > 0 ? ind->fit_sum / ind->n_eval : -HUGE_VAL; }

static uint64_t job_seed(const ga_t *ga, int ind, int trial)
{
    uint64_t s = ga->seed * UINT64_C(0x9e3779b97f4a7c15) + (uint64_t)ga->gen * UINT64_C(1000003) +
                 (uint64_t)ind * UINT64_C(7919) + (uint64_t)trial * UINT64_C(104729);
    uint64_t v = ga_splitmix(&s);
    return v != 0u ? v : 1u;
}

size_t ga_jobs(const ga_t *ga, ga_job_t *jobs, size_t max)
{
    size_t n = 0;
    for (int i = 0; i < ga->params.pop; i++) {
        const ga_ind_t *d = &ga->ind[i];
        for (int t = d->n_eval; t < d->want && n < max; t++) {
            jobs[n].ind = i;
            jobs[n].trial = t;
            jobs[n].seed = job_seed(ga, i, t);
            n++;
        }
    }
    return n;
}

ga_status_t ga_record(ga_t *ga, int ind, double fitness)
{
    if (ga == NULL || ind < 0 || ind >= ga->params.pop || !isfinite(fitness)) {
        return GA_ERR_ARG;
    }
    ga->ind[ind].fit_sum += fitness;
    ga->ind[ind].n_eval++;
    return GA_OK;
}

int ga_best(const ga_t *ga)
{
    int b = -1;
    for (int i = 0; i < ga->params.pop; i++) {
        if (ga->ind[i].n_eval > 0 && (b < 0 || ga_mean_fitness(&ga->ind[i]) > ga_mean_fitness(&ga->ind[b]))) {
            b = i;
        }
    }
    return b;
}

static int tournament(const ga_t *ga, const int *rank, uint64_t *rng)
{
    /* rank[] is sorted best first: the winner is the smallest rank position drawn */
    int best = ga->params.pop;
    for (int k = 0; k < ga->params.tournament; k++) {
        int r = below(rng, ga->params.pop);
        best = r < best ? r : best;
    }
    return rank[best];
}

ga_status_t ga_next(ga_t *ga, double wall_s)
{
    if (ga == NULL || !ga_params_valid(&ga->params)) {
        return GA_ERR_ARG;
    }
    if (ga->gen >= GA_MAX_GEN) {
        return GA_ERR_FULL;
    }
    const ga_params_t *p = &ga->params;
    int rank[GA_MAX_POP];
    for (int i = 0; i < GA_MAX_POP; i++) { /* every entry: the sort below reads only pop */
        rank[i] = i;
    }
    /* insertion sort by mean fitness, best first; ties by index (deterministic) */
    for (int i = 1; i < p->pop; i++) {
        int v = rank[i], j = i - 1;
        double fv = ga_mean_fitness(&ga->ind[v]);
        while (j >= 0 && ga_mean_fitness(&ga->ind[rank[j]]) < fv) {
            rank[j + 1] = rank[j];
            j--;
        }
        rank[j + 1] = v;
    }
    ga_gen_stats_t *h = &ga->hist[ga->gen];
    double sum = 0;
    for (int i = 0; i < p->pop; i++) {
        sum += ga->ind[i].n_eval > 0 ? ga_mean_fitness(&ga->ind[i]) : 0;
    }
    h->best = ga_mean_fitness(&ga->ind[rank[0]]);
    h->mean = sum / p->pop;
    memcpy(h->best_genes, ga->ind[rank[0]].g, sizeof h->best_genes);
    h->wall_s = wall_s;

    ga_ind_t next[GA_MAX_POP];
    memset(next, 0, sizeof next);
    for (int e = 0; e < p->elite; e++) {
        next[e] = ga->ind[rank[e]]; /* keeps its trials and gets trials_reeval more */
        next[e].want = next[e].n_eval + p->trials_reeval;
    }
    for (int i = p->elite; i < p->pop; i++) {
        const ga_ind_t *a = &ga->ind[tournament(ga, rank, &ga->rng)];
        const ga_ind_t *b = &ga->ind[tournament(ga, rank, &ga->rng)];
        bool cross = unit(&ga->rng) < p->p_cross;
        for (int k = 0; k < p->genes; k++) {
            double v = a->g[k];
            if (cross) {
                double lo = fmin(a->g[k], b->g[k]), hi = fmax(a->g[k], b->g[k]);
                double ext = p->blx_alpha * (hi - lo);
                v = lo - ext + unit(&ga->rng) * (hi - lo + 2 * ext);
            }
            if (unit(&ga->rng) < p->p_mut) {
                v += p->sigma * gauss(&ga->rng);
            }
            next[i].g[k] = clamp01(v);
        }
        next[i].want = p->trials_new;
    }
    memcpy(ga->ind, next, sizeof next);
    ga->gen++;
    return GA_OK;
}

static void put_d(FILE *f, double v) { fprintf(f, " %a", v); }

ga_status_t ga_save(const ga_t *ga, FILE *f)
{
    const ga_params_t *p = &ga->params;
    fprintf(f, "gawalk-state 1\n");
    fprintf(f, "params %d %d %d %d", p->pop, p->genes, p->elite, p->tournament);
    put_d(f, p->p_cross);
    put_d(f, p->blx_alpha);
    put_d(f, p->p_mut);
    put_d(f, p->sigma);
    fprintf(f, " %d %d\n", p->trials_new, p->trials_reeval);
    fprintf(f, "seed %llu rng %llu gen %d\n", (unsigned long long)ga->seed, (unsigned long long)ga->rng, ga->gen);
    for (int i = 0; i < p->pop; i++) {
        fprintf(f, "ind %d %d", ga->ind[i].n_eval, ga->ind[i].want);
        put_d(f, ga->ind[i].fit_sum);
        for (int k = 0; k < p->genes; k++) {
            put_d(f, ga->ind[i].g[k]);
        }
        fprintf(f, "\n");
    }
    for (int g = 0; g < ga->gen; g++) {
        const ga_gen_stats_t *h = &ga->hist[g];
        fprintf(f, "hist");
        put_d(f, h->best);
        put_d(f, h->mean);
        put_d(f, h->wall_s);
        for (int k = 0; k < p->genes; k++) {
            put_d(f, h->best_genes[k]);
        }
        fprintf(f, "\n");
    }
    return ferror(f) ? GA_ERR_FORMAT : GA_OK;
}

ga_status_t ga_load(ga_t *ga, FILE *f)
{
    static ga_t tmp; /* host tool: one load at a time; keeps `ga` intact on a bad file */
    memset(&tmp, 0, sizeof tmp);
    int ver;
    ga_params_t *p = &tmp.params;
    unsigned long long seed, rng;
    if (fscanf(f, " gawalk-state %d", &ver) != 1 || ver != 1 ||
        fscanf(f, " params %d %d %d %d %la %la %la %la %d %d", &p->pop, &p->genes, &p->elite, &p->tournament,
               &p->p_cross, &p->blx_alpha, &p->p_mut, &p->sigma, &p->trials_new, &p->trials_reeval) != 10 ||
        !ga_params_valid(p) || fscanf(f, " seed %llu rng %llu gen %d", &seed, &rng, &tmp.gen) != 3 || tmp.gen < 0 ||
        tmp.gen > GA_MAX_GEN) {
        return GA_ERR_FORMAT;
    }
    tmp.seed = (uint64_t)seed;
    tmp.rng = (uint64_t)rng;
    for (int i = 0; i < p->pop; i++) {
        if (fscanf(f, " ind %d %d %la", &tmp.ind[i].n_eval, &tmp.ind[i].want, &tmp.ind[i].fit_sum) != 3 ||
            tmp.ind[i].n_eval < 0 || tmp.ind[i].want < 0) {
            return GA_ERR_FORMAT;
        }
        for (int k = 0; k < p->genes; k++) {
            if (fscanf(f, " %la", &tmp.ind[i].g[k]) != 1) {
                return GA_ERR_FORMAT;
            }
        }
    }
    for (int g = 0; g < tmp.gen; g++) {
        ga_gen_stats_t *h = &tmp.hist[g];
        if (fscanf(f, " hist %la %la %la", &h->best, &h->mean, &h->wall_s) != 3) {
            return GA_ERR_FORMAT;
        }
        for (int k = 0; k < p->genes; k++) {
            if (fscanf(f, " %la", &h->best_genes[k]) != 1) {
                return GA_ERR_FORMAT;
            }
        }
    }
    *ga = tmp;
    return GA_OK;
}
