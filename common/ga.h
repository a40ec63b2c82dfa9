/*
 * ga.h - the genetic algorithm of the GA walk learner (team report section 5; Chernova & Veloso
 * 2004): a real-coded GA over genes in [0, 1], written for noisy fitness.
 *
 * One generation: every individual not yet evaluated gets `trials_new` trials, every elite carried
 * over gets `trials_reeval` more (re-evaluation: an individual's fitness is the mean of ALL its
 * trials, so one lucky trial cannot keep it on top); then the population is ranked by that mean,
 * the `elite` best are carried over unchanged (with their trial sums), and the rest are bred:
 * tournament selection (size `tournament`), blend crossover BLX-alpha with probability
 * `p_cross` (else a copy of the first parent), Gaussian mutation of each gene with probability
 * `p_mut` and deviation `sigma`, clamped to [0, 1].
 *
 * Trials are jobs (ga_jobs): independent, each with its own seed derived from (run seed,
 * generation, individual, trial index), so results do not depend on which process or machine ran
 * them or in what order. The state (ga_save / ga_load) is text with exact (hex) doubles: a run
 * stopped and resumed gives the same numbers as one run straight through.
 * Portable C11 + libc (stdio for the state file): no OS calls, no heap.
 */
#ifndef COMMON_GA_H
#define COMMON_GA_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define GA_MAX_GENES 32
#define GA_MAX_POP 128
#define GA_MAX_GEN 1000
#define GA_MAX_JOBS (GA_MAX_POP * 4)

typedef struct {
    int pop;
    int genes;
    int elite;
    int tournament;
    double p_cross;
    double blx_alpha;
    double p_mut;
    double sigma;
    int trials_new;
    int trials_reeval;
} ga_params_t;

typedef struct {
    double g[GA_MAX_GENES];
    double fit_sum; /* sum of all its trials' fitness */
    int n_eval;     /* trials so far */
    int want;       /* trials it must have by the end of this generation */
} ga_ind_t;

typedef struct {
    int ind;       /* individual index */
    int trial;     /* trial number of this individual (its n_eval when issued) */
    uint64_t seed; /* noise seed for the trial, never 0 */
} ga_job_t;

typedef struct {
    double best; /* best mean fitness after this generation's trials */
    double mean; /* population mean */
    double best_genes[GA_MAX_GENES];
    double wall_s; /* cumulative wall time (reporting only; not part of the results) */
} ga_gen_stats_t;

typedef struct {
    ga_params_t params;
    uint64_t seed;
    uint64_t rng;
    int gen; /* generations completed */
    ga_ind_t ind[GA_MAX_POP];
    ga_gen_stats_t hist[GA_MAX_GEN];
} ga_t;

typedef enum { GA_OK = 0, GA_ERR_ARG, GA_ERR_FULL, GA_ERR_FORMAT } ga_status_t;

void ga_default_params(ga_params_t *p, int genes);
bool ga_params_valid(const ga_params_t *p);

/* Random population (genes uniform in [0, 1]) from `seed`; `seed_genes` (may be NULL) replaces
 * individual 0 (to start from a known gait instead of purely random). */
ga_status_t ga_init(ga_t *ga, const ga_params_t *p, uint64_t seed, const double *seed_genes);

/* The trials this generation still needs; returns the count (<= max). */
size_t ga_jobs(const ga_t *ga, ga_job_t *jobs, size_t max);

/* Adds one trial's fitness to individual `ind`. */
ga_status_t ga_record(ga_t *ga, int ind, double fitness);

double ga_mean_fitness(const ga_ind_t *ind);

/* Ranks, records the generation's statistics (with `wall_s`), breeds the next population.
 * GA_ERR_FULL when GA_MAX_GEN generations are done. Requires every job recorded. */
ga_status_t ga_next(ga_t *ga, double wall_s);

/* Index of the best individual by mean fitness (evaluated individuals only), -1 if none. */
int ga_best(const ga_t *ga);

ga_status_t ga_save(const ga_t *ga, FILE *f);
ga_status_t ga_load(ga_t *ga, FILE *f);

/* splitmix64, exposed for the seed derivation and for tests */
uint64_t ga_splitmix(uint64_t *state);

#endif /* COMMON_GA_H */
