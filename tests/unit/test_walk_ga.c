/*
 * test_walk_ga.c - the GA core of the walk learner (common/ga.c) on functions whose optimum
 * is known by construction: it finds the optimum of a smooth function, re-evaluation stops a
 * lucky noisy individual from staying on top, runs are reproducible, save/load resumes exactly.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#include "ga.h"

static ga_t ga_a, ga_b;

/* fitness: 1 - mean squared distance to (0.3, 0.7, 0.3, 0.7, ...); maximum 1 */
static double sphere(const double *g, int n)
{
    double s = 0;
    for (int k = 0; k < n; k++) {
        double t = (k % 2) ? 0.7 : 0.3;
        s += (g[k] - t) * (g[k] - t);
    }
    return 1.0 - s / n;
}

static void run_gens(ga_t *ga, int gens, double noise, uint64_t *noise_rng)
{
    static ga_job_t jobs[GA_MAX_JOBS];
    for (int g = 0; g < gens; g++) {
        size_t n = ga_jobs(ga, jobs, GA_MAX_JOBS);
        for (size_t j = 0; j < n; j++) {
            double f = sphere(ga->ind[jobs[j].ind].g, ga->params.genes);
            if (noise > 0) {
                /* heavy-tailed noise from the job's own seed: rare huge "lucky" trials */
                uint64_t s = jobs[j].seed;
                double u = (double)(ga_splitmix(&s) >> 11) / 9007199254740992.0;
                f += u > 0.997 ? noise : 0.0;
                (void)noise_rng;
            }
            assert_int_equal(ga_record(ga, jobs[j].ind, f), GA_OK);
        }
        assert_int_equal(ga_next(ga, 0.0), GA_OK);
    }
}

static void test_finds_known_optimum(void **state)
{
    (void)state;
    ga_params_t p;
    ga_default_params(&p, 6);
    assert_int_equal(ga_init(&ga_a, &p, 42u, NULL), GA_OK);
    run_gens(&ga_a, 60, 0.0, NULL);
    const double *best = ga_a.hist[ga_a.gen - 1].best_genes;
    for (int k = 0; k < 6; k++) {
        assert_true(fabs(best[k] - ((k % 2) ? 0.7 : 0.3)) < 0.05);
    }
    /* elitism: the best never gets worse without noise */
    for (int g = 1; g < ga_a.gen; g++) {
        assert_true(ga_a.hist[g].best >= ga_a.hist[g - 1].best - 1e-12);
    }
    assert_true(ga_a.hist[ga_a.gen - 1].mean > ga_a.hist[0].mean);
}

/* Longest run of generations in which the same genes were reported best with a mean above
 * the true maximum 1 (only a lucky trial can put it there). */
static int lucky_streak(const ga_t *ga)
{
    int best = 0, cur = 0;
    for (int g = 0; g < ga->gen; g++) {
        bool lucky = ga->hist[g].best > 1.5;
        bool same = g > 0 &&
                    memcmp(ga->hist[g].best_genes, ga->hist[g - 1].best_genes, sizeof ga->hist[g].best_genes) == 0;
        cur = lucky ? (same ? cur + 1 : 1) : 0;
        best = cur > best ? cur : best;
    }
    return best;
}

/* With rare (0.3 %) +5 lucky trials: without re-evaluation the first lucky individual keeps its
 * mean of ~6 and stays on top for the rest of the run; with re-evaluation (every elite gets a
 * trial each generation, fitness = mean of all its trials) its mean falls as 1 + 5/k and it is
 * overtaken, and the well-tested individuals converge to the true optimum. */
static void test_reevaluation_defeats_luck(void **state)
{
    (void)state;
    ga_params_t p;
    ga_default_params(&p, 6);
    p.trials_new = 1;
    p.trials_reeval = 1;
    assert_int_equal(ga_init(&ga_a, &p, 5u, NULL), GA_OK);
    run_gens(&ga_a, 80, 5.0, NULL);
    p.trials_reeval = 0;
    assert_int_equal(ga_init(&ga_b, &p, 5u, NULL), GA_OK);
    run_gens(&ga_b, 80, 5.0, NULL);
    int with = lucky_streak(&ga_a), without = lucky_streak(&ga_b);
    int frac_with = 0, frac_without = 0;
    for (int g = 40; g < 80; g++) {
        frac_with += ga_a.hist[g].best > 1.5;
        frac_without += ga_b.hist[g].best > 1.5;
    }
    print_message("lucky individual on top: longest streak %d / %d generations, %d / %d of the "
                  "last 40 (with / without re-evaluation)\n",
                  with, without, frac_with, frac_without);
    assert_true(frac_without == 40); /* once lucky, always on top */
    assert_true(frac_with <= 20);
    assert_true(with < without);
    /* and what it reports at the end is a truly good gait, not a lucky one */
    assert_true(ga_a.hist[79].best < 1.5);
    print_message("true fitness of the final best: %.4f (optimum 1)\n", sphere(ga_a.hist[79].best_genes, 6));
    assert_true(sphere(ga_a.hist[79].best_genes, 6) > 0.99);
}

static void test_reproducible_and_resumable(void **state)
{
    (void)state;
    ga_params_t p;
    ga_default_params(&p, 5);
    assert_int_equal(ga_init(&ga_a, &p, 9u, NULL), GA_OK);
    run_gens(&ga_a, 20, 0.0, NULL);
    /* the same run in two halves with a save / load between */
    assert_int_equal(ga_init(&ga_b, &p, 9u, NULL), GA_OK);
    run_gens(&ga_b, 8, 0.0, NULL);
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(ga_save(&ga_b, f), GA_OK);
    rewind(f);
    memset(&ga_b, 0, sizeof ga_b);
    assert_int_equal(ga_load(&ga_b, f), GA_OK);
    fclose(f);
    run_gens(&ga_b, 12, 0.0, NULL);
    assert_int_equal(ga_a.gen, ga_b.gen);
    assert_memory_equal(ga_a.ind, ga_b.ind, sizeof ga_a.ind);
    assert_int_equal(ga_a.rng, ga_b.rng);
    for (int g = 0; g < 20; g++) {
        assert_true(ga_a.hist[g].best == ga_b.hist[g].best);
    }
    /* a different seed gives a different run */
    assert_int_equal(ga_init(&ga_b, &p, 10u, NULL), GA_OK);
    assert_true(memcmp(ga_a.ind[0].g, ga_b.ind[0].g, sizeof ga_a.ind[0].g) != 0);
}

static void test_jobs_and_bad_input(void **state)
{
    (void)state;
    ga_params_t p;
    ga_default_params(&p, 4);
    p.pop = 10;
    p.elite = 2;
    p.trials_new = 2;
    p.trials_reeval = 1;
    assert_int_equal(ga_init(&ga_a, &p, 1u, NULL), GA_OK);
    static ga_job_t jobs[GA_MAX_JOBS];
    assert_int_equal(ga_jobs(&ga_a, jobs, GA_MAX_JOBS), 20); /* 10 new x 2 */
    run_gens(&ga_a, 1, 0.0, NULL);
    /* 2 elites x 1 re-evaluation + 8 new x 2 */
    size_t n = ga_jobs(&ga_a, jobs, GA_MAX_JOBS);
    assert_int_equal(n, 18);
    for (size_t j = 0; j < n; j++) {
        assert_true(jobs[j].seed != 0u);
        for (size_t k = 0; k < j; k++) {
            assert_true(jobs[k].seed != jobs[j].seed);
        }
    }
    assert_int_equal(ga_record(&ga_a, -1, 1.0), GA_ERR_ARG);
    assert_int_equal(ga_record(&ga_a, 10, 1.0), GA_ERR_ARG);
    assert_int_equal(ga_record(&ga_a, 0, NAN), GA_ERR_ARG);
    p.elite = p.pop;
    assert_int_equal(ga_init(&ga_b, &p, 1u, NULL), GA_ERR_ARG);
    /* a corrupt state file is refused and leaves the GA as it was */
    ga_b = ga_a;
    FILE *f = tmpfile();
    fputs("gawalk-state 1\nparams 10 4 2 3 junk\n", f);
    rewind(f);
    assert_int_equal(ga_load(&ga_b, f), GA_ERR_FORMAT);
    fclose(f);
    assert_memory_equal(&ga_b, &ga_a, sizeof ga_a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finds_known_optimum),
        cmocka_unit_test(test_reevaluation_defeats_luck),
        cmocka_unit_test(test_reproducible_and_resumable),
        cmocka_unit_test(test_jobs_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
