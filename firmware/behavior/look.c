/* look.c - the active-localisation head skill; see look.h. */
#include "behavior/look.h"

#include "fix/fix.h"


void look_default_params(look_params_t *p)
{
    p->dwell_us = 450000; /* 0.15 s there, about 0.15 s on it (4-5 frames), 0.15 s back */
    p->gap_us = 2500000;
    p->gap_unsure_us = 1200000;
    p->tilt_bam = -910; /* -5 deg: beacons and goals from 0.5 m to across the field */
}

look_status_t look_init(look_t *l, const look_params_t *p)
{
    if (l == 0 || p == 0 || p->dwell_us <= 0 || p->gap_us < 0 || p->gap_unsure_us < 0) {
        return LOOK_ERR_ARG;
    }
    l->params = *p;
    l->until_us = 0;
    l->next_us = 0;
    l->bearing_bam = 0;
    l->glances = 0;
    return LOOK_OK;
}

look_status_t look_update(look_t *l, const look_in_t *in, look_out_t *out)
{
    if (l == 0 || in == 0 || out == 0) {
        return LOOK_ERR_ARG;
    }
    const look_params_t *p = &l->params;
    out->glancing = false;
    if (in->t_us >= l->until_us && in->wanted && in->allowed && in->target_valid && in->t_us >= l->next_us) {
        l->until_us = in->t_us + p->dwell_us;
        l->next_us = l->until_us + (in->unsure ? p->gap_unsure_us : p->gap_us);
        l->bearing_bam = in->target_bearing_bam;
        l->glances++;
    }
    /* A glance runs to its end unless the ball comes close: then the head goes back at once. */
    if (in->t_us < l->until_us && in->allowed) {
        out->glancing = true;
        out->head.pan_bam = fix_clamp(l->bearing_bam, -HAL_HEAD_PAN_MAX_BAM, HAL_HEAD_PAN_MAX_BAM);
        out->head.tilt_bam = p->tilt_bam;
        out->head.nod_bam = 0;
    } else if (in->t_us < l->until_us) {
        l->until_us = in->t_us;
    }
    return LOOK_OK;
}
