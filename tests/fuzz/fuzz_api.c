/* Fuzz target (c): random sequences of C API calls decoded from the input.
 *
 * The input is a little program: each operation is one opcode byte followed
 * by the argument bytes it consumes (a short input reads as zeros). Handles
 * live in small slot tables; an argument naming an empty slot, or the
 * "NULL" slot, passes NULL. Numbers come from tables of edge values (0, -0,
 * NaN, +-inf, denormals, the range ends of a parameter and their neighbours,
 * ROVER_MAX_* and one past them) or raw bytes.
 *
 * Checked on every call: the status is OK or a documented code, never
 * ROVER_E_INTERNAL, and a non-OK status leaves a non-empty rover_last_error()
 * (FZ_CALL); outputs are untouched on failure where the headers promise it.
 * Checked on the results: a refused set keeps the old value; dumps
 * round-trip; reward and step count bookkeeping of the simulator; the
 * observation lies in the abstraction's domain and both index functions
 * agree; an evaluation's summary agrees with its returns and does not
 * depend on the thread count; batch autoreset; learner episode counts.
 * ASan/UBSan/LSan catch the rest. Work per input is bounded (a budget of
 * simulated steps) so that a single input stays fast. */
#include <float.h>
#include <limits.h>

#include "fuzz_common.h"

#define NS 4 /* slots per handle type */
#define MAX_OPS 96
#define STEP_BUDGET 3000000.0 /* estimated simulator steps per input */

typedef struct {
    const uint8_t *p;
    size_t n;
} input;

static uint8_t u8(input *in) {
    if (!in->n) return 0;
    --in->n;
    return *in->p++;
}
/* Each read is its own statement: C leaves the order of evaluation of
 * operands and arguments unspecified, and the replay build (gcc) must decode
 * an input exactly as the fuzzing build (clang) did. For the same reason no
 * expression below calls two readers unless a sequence point separates them. */
static uint16_t u16(input *in) {
    uint16_t lo = u8(in);
    uint16_t hi = u8(in);
    return (uint16_t)(lo | (hi << 8));
}
static uint32_t u32(input *in) {
    uint32_t lo = u16(in);
    uint32_t hi = u16(in);
    return lo | (hi << 16);
}
static uint64_t u64(input *in) {
    uint64_t lo = u32(in);
    uint64_t hi = u32(in);
    return lo | (hi << 32);
}

static double edge_double(input *in) {
    switch (u8(in) % 18) {
        case 0: return 0.0;
        case 1: return -0.0;
        case 2: return NAN;
        case 3: return INFINITY;
        case 4: return -INFINITY;
        case 5: return DBL_MIN;
        case 6: return 4.9e-324;
        case 7: return DBL_MAX;
        case 8: return -1.0;
        case 9: return (double)u8(in);
        case 10: {
            uint64_t bits = u64(in);
            double d;
            memcpy(&d, &bits, sizeof d);
            return d;
        }
        case 11: return u16(in) / 1000.0;
        case 12: return 1.0;
        case 13: return 1e-3;
        case 14: return -(double)u16(in);
        case 15: return 1e308;
        default: return u32(in) / 4294967296.0;
    }
}

static uint64_t edge_u64(input *in, uint64_t small_max) {
    switch (u8(in) % 10) {
        case 0: return 0;
        case 1: return 1;
        case 2: return UINT64_MAX;
        case 3: return UINT64_MAX - 1;
        case 4: return (uint64_t)1 << 63;
        case 5: return u64(in);
        case 6: return u32(in);
        default: return small_max ? u8(in) % (small_max + 1) : u8(in);
    }
}

static const char *setting_name(input *in) {
    static const char *names[] = {"alpha", "epsilon", "initial_q", "", "Alpha", "alpha ", NULL};
    return names[u8(in) % 7];
}

/* ---- handle tables --------------------------------------------------------- */

typedef struct {
    int mode;         /* 0 importance >= 5, 1 alternate, 2 invalid after period, 3 always invalid */
    unsigned period;
    size_t states;    /* abstract states of the policy's abstraction */
    unsigned long calls;
} policy_ctx;

typedef struct {
    unsigned stop_after; /* 0: never stop */
    unsigned calls;
    uint64_t last_done;
    uint64_t eval_episodes;
} progress_ctx;

typedef struct {
    rover_model *model[NS];
    rover_sim *sim[NS];
    rover_abstraction *abs[NS];
    rover_policy *pol[NS];
    policy_ctx *pctx[NS];
    rover_learner *lrn[NS];
    progress_ctx *lctx[NS];
    double lcost[NS]; /* estimated steps per episode of the learner's model */
    rover_batch *batch[NS];
    int batch_pending[NS][8]; /* 1 where the previous step terminated */
    int batch_has_abs[NS];
    size_t batch_n[NS];
    double budget;
    const char *saved_kind; /* what the scratch file holds, for the record */
} world;

static int slot(input *in) { return u8(in) % (NS + 1); } /* NS: the NULL slot */

/* A handle argument read from the input: a slot's handle, or NULL. */
#define PICK(w, table, in) pick_##table((w), (in))
#define DEFINE_PICK(table, type) \
    static type *pick_##table(world *w, input *in) { \
        int i_ = slot(in);                          \
        return i_ < NS ? w->table[i_] : NULL;       \
    }
DEFINE_PICK(model, rover_model)
DEFINE_PICK(sim, rover_sim)
DEFINE_PICK(abs, rover_abstraction)
DEFINE_PICK(pol, rover_policy)
DEFINE_PICK(lrn, rover_learner)


static void destroy_policy(world *w, int i) {
    rover_policy_destroy(w->pol[i]);
    free(w->pctx[i]);
    w->pol[i] = NULL;
    w->pctx[i] = NULL;
}

static void destroy_learner(world *w, int i) {
    rover_learner_destroy(w->lrn[i]);
    free(w->lctx[i]);
    w->lrn[i] = NULL;
    w->lctx[i] = NULL;
}

/* Estimated primitive steps of one episode: the day over the shortest action. */
static double episode_cost(const rover_model *m) {
    if (!m) return 1.0;
    double day = 12, t[4] = {1, 1, 1, 1};
    const char *names[4] = {"picture_time_min", "spectrometer_time_min", "wait_time", "traverse_time_min"};
    FZ_CHECK(FZ_CALL(rover_model_get(m, "day_length", &day)) == ROVER_OK, "day_length");
    double shortest = INFINITY;
    for (int i = 0; i < 4; ++i) {
        FZ_CHECK(FZ_CALL(rover_model_get(m, names[i], &t[i])) == ROVER_OK, "%s", names[i]);
        if (t[i] < shortest) shortest = t[i];
    }
    return day / shortest + 10.0;
}

/* Spend budget for `episodes` episodes of cost `cost`; 0 if unaffordable. */
static int afford(world *w, double cost, uint64_t episodes) {
    double need = cost * (double)episodes;
    if (need > w->budget) return 0;
    w->budget -= need;
    return 1;
}

/* Episode counts: mostly small, sometimes past the 256-episode block size so
 * that evaluations really run on several threads, sometimes invalid. */
static uint64_t episodes_arg(input *in, double cost) {
    switch (u8(in) % 12) {
        case 0: return 0;
        case 1: return ROVER_MAX_EPISODES + 1;
        case 2: return UINT64_MAX;
        case 3: return cost < 400 ? 257 + u8(in) * 2u : 2;
        default: return 1 + u8(in) % 4;
    }
}

static uint32_t threads_arg(input *in) {
    switch (u8(in) % 8) {
        case 0: return 0;
        case 1: return ROVER_MAX_THREADS + 1;
        case 2: return UINT32_MAX;
        case 3: return 3;
        case 4: return 2;
        default: return 1;
    }
}

static uint32_t bins_arg(input *in) {
    switch (u8(in) % 14) {
        case 0: return 0;
        case 1: return ROVER_MAX_BINS;
        case 2: return ROVER_MAX_BINS + 1;
        case 3: return UINT32_MAX;
        case 4: return 3;
        case 5: return 6;
        case 6: return 2;
        case 7: return u8(in);
        case 8: return 5 + u8(in) % 60;
        default: return 1;
    }
}

/* A parameter value: the ends of its range, their neighbours outside it, a
 * point inside, the current value, or an edge double. */
static double param_value(input *in, size_t index, const rover_model *m, const char *name) {
    double lo = 0, hi = 0;
    int integer = 0;
    if (FZ_CALL(rover_model_param_info(index, NULL, NULL, &lo, &hi, &integer)) != ROVER_OK) return edge_double(in);
    double frac = u16(in) / 65535.0;
    switch (u8(in) % 9) {
        case 0: return lo;
        case 1: return hi;
        case 2: return nextafter(lo, -INFINITY);
        case 3: return nextafter(hi, INFINITY);
        case 4: {
            double v = lo + frac * (hi - lo);
            return integer ? floor(v) : v;
        }
        case 5: {
            double cur = 0;
            if (m && name) rover_model_get(m, name, &cur);
            return cur;
        }
        case 6: return lo + (hi - lo) * 0.5 + 0.25; /* not an integer for integer ranges */
        default: return edge_double(in);
    }
}

/* ---- callbacks --------------------------------------------------------------- */

static int policy_callback(const double *obs, size_t obs_len, size_t abstract_state, void *user_data) {
    policy_ctx *c = (policy_ctx *)user_data;
    FZ_CHECK(obs != NULL && obs_len == ROVER_OBS_SIZE, "callback obs_len %zu", obs_len);
    FZ_CHECK(abstract_state < c->states, "callback abstract_state %zu of %zu", abstract_state, c->states);
    double imp = obs[ROVER_OBS_IMPORTANCE];
    FZ_CHECK(imp >= 0 && imp <= 9 && imp == floor(imp), "callback importance %g", imp);
    FZ_CHECK(obs[ROVER_OBS_TIME] >= 0 && obs[ROVER_OBS_BATTERY] >= 0, "callback time/battery");
    unsigned long k = __atomic_add_fetch(&c->calls, 1, __ATOMIC_RELAXED);
    switch (c->mode) {
        case 0: return imp >= 5 ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
        case 1: return (int)(k & 1);
        case 2: return k > c->period ? 7 : (int)(k & 1);
        default: return -1;
    }
}

static int progress_callback(uint64_t done, uint64_t total, double mean_return, double eval_mean, void *user_data) {
    progress_ctx *c = (progress_ctx *)user_data;
    FZ_CHECK(done <= total && done > c->last_done, "progress %llu of %llu after %llu", (unsigned long long)done,
             (unsigned long long)total, (unsigned long long)c->last_done);
    FZ_CHECK(isfinite(mean_return) && mean_return >= 0, "progress mean_return %g", mean_return);
    FZ_CHECK(c->eval_episodes ? isfinite(eval_mean) : isnan(eval_mean), "progress eval_mean %g with %llu episodes",
             eval_mean, (unsigned long long)c->eval_episodes);
    c->last_done = done;
    ++c->calls;
    return c->stop_after && c->calls >= c->stop_after;
}

/* ---- paths ------------------------------------------------------------------- */

static const char *path_arg(input *in) {
    switch (u8(in) % 10) {
        case 0: return NULL;
        case 1: return "";
        case 2: return fz_dir();                          /* a directory */
        case 3: return "/proc/rover-fuzz-no-such-dir/f";  /* cannot be created */
        case 4: return fz_path(4, "missing/f.json");      /* missing directory */
        case 5: return fz_path(5, "b.json");
        default: return fz_path(6, "a.json");
    }
}

/* ---- checks ------------------------------------------------------------------ */

/* Statistics of arbitrary finite values: may overflow (|x| near DBL_MAX),
 * but never be NaN, and min/max are the extremes. */
static void check_value_summary(const rover_summary *s, const double *v, size_t n) {
    FZ_CHECK(s->episodes == n, "summary of %llu values, expected %zu", (unsigned long long)s->episodes, n);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
        if (v[i] < lo) lo = v[i];
        if (v[i] > hi) hi = v[i];
    }
    FZ_CHECK(fz_same_double(s->min, lo) && fz_same_double(s->max, hi), "min/max %g %g, expected %g %g", s->min, s->max,
             lo, hi);
    FZ_CHECK(!isnan(s->mean) && !isnan(s->sd) && !(s->sd < 0), "mean %g sd %g", s->mean, s->sd);
}

static void check_summary(const rover_summary *s, uint64_t episodes) {
    FZ_CHECK(s->episodes == episodes, "summary of %llu episodes, expected %llu", (unsigned long long)s->episodes,
             (unsigned long long)episodes);
    FZ_CHECK(isfinite(s->mean) && isfinite(s->sd) && s->sd >= 0 && s->min >= 0 && s->min <= s->max, "summary values");
    double tol = 1e-9 * (fabs(s->max) + 1.0);
    FZ_CHECK(s->mean >= s->min - tol && s->mean <= s->max + tol, "mean %g outside [%g, %g]", s->mean, s->min, s->max);
    if (episodes == 1) FZ_CHECK(s->sd == 0 && s->se == 0, "sd of one episode");
}

static void check_obs_with(const rover_abstraction *a, const rover_sim *s) {
    size_t via_sim = 0, via_obs = 0, states = 0;
    if (!a || !s) return;
    int rc = FZ_CALL(rover_abstraction_index_sim(a, s, &via_sim));
    if (rc != ROVER_OK) {
        FZ_CHECK(rc == ROVER_E_MISMATCH, "index_sim: %s", rover_status_name(rc));
        return;
    }
    double obs[ROVER_OBS_SIZE];
    FZ_CHECK(FZ_CALL(rover_sim_observe(s, obs, ROVER_OBS_SIZE)) == ROVER_OK, "observe");
    rc = FZ_CALL(rover_abstraction_index(a, obs, ROVER_OBS_SIZE, &via_obs));
    FZ_CHECK(rc == ROVER_OK, "the observation of a fitting simulator is outside the abstraction's domain: %s",
             rover_last_error());
    FZ_CHECK(via_sim == via_obs, "index_sim %zu != index(observe) %zu", via_sim, via_obs);
    FZ_CHECK(FZ_CALL(rover_abstraction_state_count(a, &states)) == ROVER_OK && via_sim < states,
             "index %zu of %zu states", via_sim, states);
}

/* ---- operations -------------------------------------------------------------- */

static void op_model(world *w, input *in, int which) {
    static char sentinel;
    int i = slot(in);
    rover_model *m = (rover_model *)&sentinel;
    int rc;
    switch (which) {
        case 0: rc = FZ_CALL(rover_model_create(i < NS ? &m : NULL)); break;
        case 1: {
            uint8_t len = u8(in);
            char buf[256];
            size_t n = 0;
            while (n < len && in->n) buf[n++] = (char)u8(in);
            rc = FZ_CALL(rover_model_create_from_json(i < NS ? &m : NULL, u8(in) % 8 ? buf : NULL, n));
            break;
        }
        case 2: {
            const rover_model *src = PICK(w, model, in);
            rc = FZ_CALL(rover_model_clone(i < NS ? &m : NULL, src));
            break;
        }
        default: rc = FZ_CALL(rover_model_create_from_file(i < NS ? &m : NULL, path_arg(in))); break;
    }
    if (rc != ROVER_OK) {
        FZ_CHECK(m == (rover_model *)&sentinel, "model out written on failure");
        return;
    }
    FZ_CHECK(i < NS && m != (rover_model *)&sentinel && m != NULL, "model create");
    rover_model_destroy(w->model[i]);
    w->model[i] = m;
}

static void op_model_set(world *w, input *in) {
    rover_model *m = PICK(w, model, in);
    size_t count = rover_model_param_count();
    size_t idx = u8(in) % (count + 3);
    const char *name = NULL;
    if (idx < count) FZ_CHECK(FZ_CALL(rover_model_param_info(idx, &name, NULL, NULL, NULL, NULL)) == ROVER_OK, "info");
    else if (idx == count) name = "no_such_parameter";
    else if (idx == count + 1) name = "Day_Length";
    double v = param_value(in, idx, m, name);
    double before = 0, after = 0;
    uint64_t fp_before = 0, fp_after = 0;
    int known = m && idx < count;
    if (known) {
        FZ_CALL(rover_model_get(m, name, &before));
        FZ_CALL(rover_model_fingerprint(m, &fp_before));
    }
    int rc = FZ_CALL(rover_model_set(m, name, v));
    if (!known) {
        FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT, "set on a NULL model or unknown name: %s", rover_status_name(rc));
        return;
    }
    FZ_CHECK(FZ_CALL(rover_model_get(m, name, &after)) == ROVER_OK, "get");
    FZ_CALL(rover_model_fingerprint(m, &fp_after));
    if (rc == ROVER_OK) {
        FZ_CHECK(isfinite(v) && after == v, "set %s = %.17g reads back %.17g", name, v, after);
    } else {
        FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT, "set: %s", rover_status_name(rc));
        FZ_CHECK(fz_same_double(before, after) && fp_before == fp_after, "a refused set changed %s", name);
    }
}

static void op_model_query(world *w, input *in) {
    rover_model *m = PICK(w, model, in);
    size_t need = 0;
    size_t cap = u8(in);
    size_t *needp = u8(in) & 1 ? &need : NULL;
    int rc = FZ_CALL(rover_model_to_json(m, NULL, cap, needp));
    if (rc != ROVER_OK || !m) return;
    FZ_CHECK(need > 1, "needed %zu", need);
    char *buf = (char *)malloc(need);
    FZ_CHECK(FZ_CALL(rover_model_to_json(m, buf, need, NULL)) == ROVER_OK, "dump");
    rover_model *back = NULL;
    FZ_CHECK(FZ_CALL(rover_model_create_from_json(&back, buf, need - 1)) == ROVER_OK, "reload dump: %s",
             rover_last_error());
    uint64_t f1 = 0, f2 = 0;
    FZ_CALL(rover_model_fingerprint(m, &f1));
    FZ_CALL(rover_model_fingerprint(back, &f2));
    FZ_CHECK(f1 == f2, "fingerprint changed by a round trip");
    rover_model_destroy(back);
    free(buf);
    double v;
    FZ_CHECK(FZ_CALL(rover_model_get(m, u8(in) & 1 ? NULL : "x", &v)) == ROVER_E_INVALID_ARGUMENT, "get bad name");
}

static void op_model_save(world *w, input *in) {
    rover_model *m = PICK(w, model, in);
    const char *path = path_arg(in);
    int rc = FZ_CALL(rover_model_save(m, path));
    if (rc == ROVER_OK) w->saved_kind = "params";
}

static void op_sim_create(world *w, input *in) {
    static char sentinel;
    int i = slot(in);
    rover_sim *s = (rover_sim *)&sentinel;
    const rover_model *m = PICK(w, model, in);
    uint64_t seed = edge_u64(in, 10);
    int rc = FZ_CALL(rover_sim_create(i < NS ? &s : NULL, m, seed));
    if (rc != ROVER_OK) {
        FZ_CHECK(s == (rover_sim *)&sentinel, "sim out written on failure");
        return;
    }
    rover_sim_destroy(w->sim[i]);
    w->sim[i] = s;
}

static void op_sim_reset(world *w, input *in) {
    rover_sim *s = PICK(w, sim, in);
    int rc;
    if (u8(in) & 1) {
        uint64_t seed = edge_u64(in, 10);
        uint64_t episode = edge_u64(in, 10);
        rc = FZ_CALL(rover_sim_reset(s, seed, episode));
    } else {
        rc = FZ_CALL(rover_sim_reset_next(s));
    }
    if (rc == ROVER_OK) {
        int done = -1;
        uint64_t steps = 1;
        double total = -1;
        FZ_CALL(rover_sim_is_done(s, &done));
        FZ_CALL(rover_sim_step_count(s, &steps));
        FZ_CALL(rover_sim_total_reward(s, &total));
        FZ_CHECK(done == 0 && steps == 0 && total == 0.0, "state after reset");
    } else {
        FZ_CHECK(s == NULL, "reset of a live simulator failed");
    }
}

static void op_sim_act(world *w, input *in, int kind) {
    rover_sim *s = PICK(w, sim, in);
    int done_before = 0;
    uint64_t steps_before = 0;
    double total_before = 0;
    if (s) {
        FZ_CALL(rover_sim_is_done(s, &done_before));
        FZ_CALL(rover_sim_step_count(s, &steps_before));
        FZ_CALL(rover_sim_total_reward(s, &total_before));
    }
    double reward = -1;
    int done = -1;
    uint32_t nsteps = 0;
    uint8_t outs = u8(in);
    double *rp = outs & 1 ? &reward : NULL;
    int *dp = outs & 2 ? &done : NULL;
    int rc;
    int arg = 0;
    if (kind == 0) {
        arg = u8(in) % 8 == 7 ? (int)u32(in) : (int)(u8(in) % 6) - 1;
        rc = FZ_CALL(rover_sim_step(s, arg, rp, dp));
    } else if (kind == 1) {
        rc = FZ_CALL(rover_sim_investigate(s, rp, dp, outs & 4 ? &nsteps : NULL));
    } else {
        arg = (int)(u8(in) % 4) - 1;
        rc = FZ_CALL(rover_sim_decide(s, arg, rp, dp));
    }
    if (!s) {
        FZ_CHECK(rc != ROVER_OK, "acting on a NULL simulator succeeded");
        return;
    }
    if (rc != ROVER_OK) {
        FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_STATE, "act: %s", rover_status_name(rc));
        if (done_before) FZ_CHECK(rc == ROVER_E_STATE || kind != 1, "acting on a finished episode: %s",
                                  rover_status_name(rc));
        uint64_t steps_after = 0;
        FZ_CALL(rover_sim_step_count(s, &steps_after));
        FZ_CHECK(steps_after == steps_before, "a refused action moved the simulator");
        return;
    }
    FZ_CHECK(!done_before, "acting on a finished episode succeeded");
    int done_after = -1;
    uint64_t steps_after = 0;
    double total_after = 0;
    FZ_CALL(rover_sim_is_done(s, &done_after));
    FZ_CALL(rover_sim_step_count(s, &steps_after));
    FZ_CALL(rover_sim_total_reward(s, &total_after));
    if (dp) FZ_CHECK(done == done_after, "done flag %d vs is_done %d", done, done_after);
    if (rp) FZ_CHECK(isfinite(reward) && reward >= 0, "reward %g", reward);
    if (kind == 0) {
        FZ_CHECK(steps_after == steps_before + 1, "a step moved the step count by %llu",
                 (unsigned long long)(steps_after - steps_before));
        if (rp) FZ_CHECK(fz_same_double(total_after, total_before + reward), "total reward bookkeeping");
    } else {
        FZ_CHECK(steps_after >= steps_before, "step count went back");
        if (kind == 1 && (outs & 4)) FZ_CHECK(steps_after - steps_before == nsteps, "investigate step count");
        if (kind == 2) FZ_CHECK(done_after || steps_after > steps_before, "a decision took no step");
    }
    for (int a = 0; a < NS; ++a) check_obs_with(w->abs[a], s);
}

static void op_sim_observe(world *w, input *in) {
    rover_sim *s = PICK(w, sim, in);
    double obs[ROVER_OBS_SIZE + 1];
    for (int i = 0; i <= ROVER_OBS_SIZE; ++i) obs[i] = -12345.0;
    size_t len = u8(in) % (ROVER_OBS_SIZE + 2);
    int rc = FZ_CALL(rover_sim_observe(s, u8(in) % 8 ? obs : NULL, len));
    if (rc != ROVER_OK) {
        for (int i = 0; i <= ROVER_OBS_SIZE; ++i) FZ_CHECK(obs[i] == -12345.0, "observe wrote on failure");
        return;
    }
    FZ_CHECK(len >= ROVER_OBS_SIZE && obs[ROVER_OBS_SIZE] == -12345.0, "observe wrote past ROVER_OBS_SIZE");
    FZ_CHECK(obs[ROVER_OBS_TIME] >= 0 && obs[ROVER_OBS_BATTERY] >= 0 && obs[ROVER_OBS_STORAGE] >= 0 &&
                 obs[ROVER_OBS_DIFFICULTY] >= 0 && obs[ROVER_OBS_DIFFICULTY] <= 2 && obs[ROVER_OBS_IMPORTANCE] >= 0 &&
                 obs[ROVER_OBS_IMPORTANCE] <= 9 && obs[ROVER_OBS_PICTURES] >= 0 && obs[ROVER_OBS_PICTURES] <= 2 &&
                 (obs[ROVER_OBS_SPECTROMETER] == 0 || obs[ROVER_OBS_SPECTROMETER] == 1),
             "observation out of its domain");
    /* NULL outputs of the other getters. */
    FZ_CHECK(FZ_CALL(rover_sim_is_done(s, NULL)) == ROVER_E_INVALID_ARGUMENT, "is_done NULL");
    FZ_CHECK(FZ_CALL(rover_sim_total_reward(s, NULL)) == ROVER_E_INVALID_ARGUMENT, "total_reward NULL");
    FZ_CHECK(FZ_CALL(rover_sim_step_count(s, NULL)) == ROVER_E_INVALID_ARGUMENT, "step_count NULL");
}

static void op_abs_create(world *w, input *in) {
    static char sentinel;
    int i = slot(in);
    rover_abstraction *a = (rover_abstraction *)&sentinel;
    rover_model *m = PICK(w, model, in);
    uint32_t tb = bins_arg(in), bb = bins_arg(in), sb = bins_arg(in), db = bins_arg(in);
    int rc = FZ_CALL(rover_abstraction_create(i < NS ? &a : NULL, m, tb, bb, sb, db));
    if (rc != ROVER_OK) {
        FZ_CHECK(a == (rover_abstraction *)&sentinel, "abstraction out written on failure");
        FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_LIMIT, "abstraction: %s", rover_status_name(rc));
        return;
    }
    size_t states = 0;
    uint32_t bins[4] = {0, 0, 0, 0};
    FZ_CHECK(FZ_CALL(rover_abstraction_state_count(a, &states)) == ROVER_OK, "states");
    FZ_CHECK(FZ_CALL(rover_abstraction_bins(a, bins)) == ROVER_OK, "bins");
    FZ_CHECK(bins[0] == tb && bins[1] == bb && bins[2] == sb && bins[3] == db, "bins read back differ");
    FZ_CHECK((uint64_t)states == (uint64_t)tb * bb * sb * db * 10 && states <= ROVER_MAX_ABSTRACT_STATES,
             "state count %zu", states);
    rover_abstraction_destroy(w->abs[i]);
    w->abs[i] = a;
}

static void op_abs_query(world *w, input *in) {
    rover_abstraction *a = PICK(w, abs, in);
    double obs[ROVER_OBS_SIZE];
    rover_sim *s = PICK(w, sim, in);
    if (s && (u8(in) & 1)) rover_sim_observe(s, obs, ROVER_OBS_SIZE);
    else for (int k = 0; k < ROVER_OBS_SIZE; ++k) obs[k] = u8(in) & 1 ? edge_double(in) : (double)(u8(in) % 4);
    size_t idx = (size_t)-7, states = 0;
    size_t len = u8(in) % 4 ? ROVER_OBS_SIZE : u8(in) % (ROVER_OBS_SIZE + 2);
    int rc = FZ_CALL(rover_abstraction_index(a, u8(in) % 8 ? obs : NULL, len, &idx));
    if (rc == ROVER_OK) {
        FZ_CALL(rover_abstraction_state_count(a, &states));
        FZ_CHECK(idx < states, "index %zu of %zu", idx, states);
    } else {
        FZ_CHECK(idx == (size_t)-7, "index written on failure");
    }
    check_obs_with(a, s);
    uint32_t bins[4];
    FZ_CALL(rover_abstraction_bins(a, u8(in) & 1 ? bins : NULL));
    FZ_CALL(rover_abstraction_state_count(a, u8(in) & 1 ? &states : NULL));
}

static void put_policy(world *w, int i, rover_policy *p, policy_ctx *ctx) {
    destroy_policy(w, i);
    w->pol[i] = p;
    w->pctx[i] = ctx;
}

static void op_policy_create(world *w, input *in, int kind) {
    static char sentinel;
    int i = slot(in);
    rover_policy *p = (rover_policy *)&sentinel;
    rover_policy **out = i < NS ? &p : NULL;
    int rc;
    policy_ctx *ctx = NULL;
    if (kind == 0) {
        int t = u8(in) % 8 == 0 ? (int)u32(in) : (int)(u8(in) % 14) - 2;
        rc = FZ_CALL(rover_policy_create_threshold(out, t));
        if (rc == ROVER_OK) FZ_CHECK(t >= 0 && t <= 10, "threshold %d accepted", t);
    } else if (kind == 1) {
        rover_abstraction *a = PICK(w, abs, in);
        size_t states = 0;
        if (a) FZ_CALL(rover_abstraction_state_count(a, &states));
        uint8_t shape = u8(in);
        size_t len = states;
        if (shape % 8 == 1) len = states ? states - 1 : 0;
        if (shape % 8 == 2) len = states + 1;
        int32_t *choices = (int32_t *)malloc((len ? len : 1) * sizeof *choices);
        uint8_t pattern = u8(in), bad = u8(in);
        for (size_t k = 0; k < len; ++k) choices[k] = (int32_t)(((k * 2654435761u) >> (pattern % 24)) & 1u);
        if (len && bad % 4 == 0) choices[(bad * 7919u) % len] = bad % 8 == 0 ? -1 : 2;
        rc = FZ_CALL(rover_policy_create_tabular(out, a, shape % 8 == 3 ? NULL : choices, len));
        free(choices);
    } else {
        rover_abstraction *a = PICK(w, abs, in);
        ctx = (policy_ctx *)calloc(1, sizeof *ctx);
        ctx->mode = u8(in) % 4;
        ctx->period = u8(in);
        if (a) rover_abstraction_state_count(a, &ctx->states);
        rc = FZ_CALL(rover_policy_create_callback(out, a, u8(in) % 8 ? policy_callback : NULL, ctx));
    }
    if (rc != ROVER_OK) {
        FZ_CHECK(p == (rover_policy *)&sentinel, "policy out written on failure");
        free(ctx);
        return;
    }
    put_policy(w, i, p, ctx);
}

static void op_policy_query(world *w, input *in) {
    rover_policy *p = PICK(w, pol, in);
    int kind = -1;
    size_t states = 0;
    int rc = FZ_CALL(rover_policy_kind_get(p, &kind));
    if (rc != ROVER_OK) return;
    FZ_CHECK(kind >= 0 && kind <= 2, "kind %d", kind);
    FZ_CHECK(FZ_CALL(rover_policy_state_count(p, &states)) == ROVER_OK, "state count");
    FZ_CHECK((states == 0) == (kind == ROVER_POLICY_THRESHOLD), "state count %zu of kind %d", states, kind);
    size_t len = u8(in) % 4 == 0 ? (states ? states - 1 : 0) : states;
    int32_t *buf = (int32_t *)malloc((states + 1) * sizeof *buf);
    rc = FZ_CALL(rover_policy_table(p, buf, len));
    FZ_CHECK((rc == ROVER_OK) == (kind == ROVER_POLICY_TABULAR && len >= states), "table: %s", rover_status_name(rc));
    free(buf);
    int32_t th[ROVER_MAX_BINS + 1];
    size_t tb = 0;
    size_t thlen = u8(in) % 4 == 0 ? u8(in) % 3 : ROVER_MAX_BINS;
    rc = FZ_CALL(rover_policy_thresholds(p, th, thlen, u8(in) & 1 ? &tb : NULL));
    if (kind == ROVER_POLICY_CALLBACK) FZ_CHECK(rc != ROVER_OK, "thresholds of a callback policy");
    if (rc == ROVER_OK) for (size_t k = 0; k < tb; ++k) FZ_CHECK(th[k] >= 0 && th[k] <= 10, "threshold %d", th[k]);
    rover_abstraction *a = NULL;
    rc = FZ_CALL(rover_policy_abstraction(p, &a));
    FZ_CHECK((rc == ROVER_OK) == (kind != ROVER_POLICY_THRESHOLD), "abstraction of kind %d", kind);
    rover_abstraction_destroy(a);
    rover_sim *s = PICK(w, sim, in);
    int choice = -1;
    rc = FZ_CALL(rover_policy_choose(p, s, &choice));
    if (rc == ROVER_OK) FZ_CHECK(choice == 0 || choice == 1, "choice %d", choice);
}


static int deterministic_policy(world *w, const rover_policy *p) {
    for (int i = 0; i < NS; ++i)
        if (w->pol[i] == p) return !w->pctx[i] || w->pctx[i]->mode == 0;
    return 1;
}

static void op_evaluate(world *w, input *in) {
    const rover_model *m = PICK(w, model, in);
    const rover_policy *p = PICK(w, pol, in);
    double cost = episode_cost(m);
    uint64_t episodes = episodes_arg(in, cost);
    uint64_t seed = edge_u64(in, 5);
    uint32_t threads = threads_arg(in);
    uint8_t outs = u8(in);
    int valid = episodes >= 1 && episodes <= ROVER_MAX_EPISODES;
    if (valid && !afford(w, cost, episodes * (outs & 8 ? 2 : 1))) return;
    size_t cap = valid ? (size_t)episodes : 4;
    double *returns = (double *)malloc((cap + 1) * sizeof *returns);
    size_t returns_len = outs % 4 == 1 ? cap - 1 : cap;
    rover_summary s, sentinel;
    memset(&sentinel, 0xa5, sizeof sentinel);
    s = sentinel;
    int rc = FZ_CALL(rover_evaluate(m, p, episodes, seed, threads, outs & 4 ? NULL : &s,
                                    outs % 4 == 2 ? NULL : returns, returns_len));
    if (rc != ROVER_OK) {
        FZ_CHECK(memcmp(&s, &sentinel, sizeof s) == 0, "summary written on failure");
        FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_MISMATCH || rc == ROVER_E_CALLBACK ||
                     rc == ROVER_E_NO_MEMORY,
                 "evaluate: %s", rover_status_name(rc));
        free(returns);
        return;
    }
    FZ_CHECK(valid && m && p, "evaluate accepted invalid arguments");
    check_summary(&s, episodes);
    if (outs % 4 != 2) {
        rover_summary r;
        FZ_CHECK(FZ_CALL(rover_summarize(returns, (size_t)episodes, &r)) == ROVER_OK, "summarize returns");
        FZ_CHECK(r.episodes == s.episodes && fz_same_double(r.min, s.min) && fz_same_double(r.max, s.max),
                 "returns disagree with the summary");
        if (episodes <= 256) FZ_CHECK(fz_same_double(r.mean, s.mean) && fz_same_double(r.sd, s.sd), "mean/sd");
    }
    if ((outs & 8) && deterministic_policy(w, p)) {
        /* The result must not depend on the number of threads. */
        rover_summary s2;
        uint32_t other = threads == 1 ? 2 : 1;
        FZ_CHECK(FZ_CALL(rover_evaluate(m, p, episodes, seed, other, &s2, NULL, 0)) == ROVER_OK, "second evaluate");
        FZ_CHECK(memcmp(&s, &s2, sizeof s) == 0, "threads %u and %u give different summaries", threads, other);
    }
    free(returns);
}

static void op_policy_file(world *w, input *in) {
    if (u8(in) & 1) {
        const rover_policy *p = PICK(w, pol, in);
        const rover_model *m = PICK(w, model, in);
        int rc = FZ_CALL(rover_policy_save(p, m, path_arg(in)));
        if (rc == ROVER_OK) w->saved_kind = "policy";
        return;
    }
    static char sentinel;
    int i = slot(in);
    const rover_model *m = PICK(w, model, in);
    rover_policy *p = (rover_policy *)&sentinel;
    uint32_t flags = u8(in) % 4;
    int rc = FZ_CALL(rover_policy_load(i < NS ? &p : NULL, m, path_arg(in), flags));
    if (rc != ROVER_OK) {
        FZ_CHECK(p == (rover_policy *)&sentinel, "policy out written on failure");
        return;
    }
    FZ_CHECK(flags <= 1, "unknown flag bits accepted");
    put_policy(w, i, p, NULL);
}

static void op_learner_create(world *w, input *in) {
    static char sentinel;
    int i = slot(in);
    rover_learner *l = (rover_learner *)&sentinel;
    const rover_model *m = PICK(w, model, in);
    int rc;
    if (u8(in) % 4) {
        const rover_abstraction *a = PICK(w, abs, in);
        uint64_t seed = edge_u64(in, 10);
        rc = FZ_CALL(rover_learner_create(i < NS ? &l : NULL, m, a, seed));
    } else {
        const char *path = path_arg(in);
        uint32_t flags = u8(in) % 4;
        rc = FZ_CALL(rover_learner_load(i < NS ? &l : NULL, m, path, flags));
    }
    if (rc != ROVER_OK) {
        FZ_CHECK(l == (rover_learner *)&sentinel, "learner out written on failure");
        return;
    }
    destroy_learner(w, i);
    w->lrn[i] = l;
    w->lcost[i] = episode_cost(m);
}

static void op_learner_settings(world *w, input *in) {
    int i = slot(in);
    rover_learner *l = i < NS ? w->lrn[i] : NULL;
    const char *name = setting_name(in);
    if (u8(in) & 1) {
        double v = edge_double(in), before = 0, after = 0;
        int known = l && name && (!strcmp(name, "alpha") || !strcmp(name, "epsilon") || !strcmp(name, "initial_q"));
        if (known) rover_learner_get(l, name, &before);
        int rc = FZ_CALL(rover_learner_set(l, name, v));
        if (!known) {
            FZ_CHECK(rc == ROVER_E_INVALID_ARGUMENT, "learner_set of an unknown setting");
            return;
        }
        FZ_CALL(rover_learner_get(l, name, &after));
        if (rc == ROVER_OK) {
            FZ_CHECK(after == v, "%s set to %g reads %g", name, v, after);
            if (!strcmp(name, "initial_q")) {
                uint64_t e = 1;
                FZ_CALL(rover_learner_episodes(l, &e));
                FZ_CHECK(e == 0, "initial_q did not reset the episode count");
            }
        } else {
            FZ_CHECK(fz_same_double(before, after), "a refused learner_set changed %s", name);
        }
        return;
    }
    if (u8(in) & 1) {
        double v;
        FZ_CALL(rover_learner_get(l, name, u8(in) % 8 ? &v : NULL));
        return;
    }
    /* Progress reporting. */
    progress_ctx *ctx = (progress_ctx *)calloc(1, sizeof *ctx);
    ctx->stop_after = u8(in) % 4;
    uint64_t every = u8(in) % 5;
    uint8_t e = u8(in);
    ctx->eval_episodes = e % 8 == 7 ? ROVER_MAX_EPISODES + 1 : e % 3;
    uint64_t before = l ? 0 : 0;
    if (l) rover_learner_episodes(l, &before);
    ctx->last_done = before;
    int with_fn = u8(in) % 4 != 0;
    int rc = FZ_CALL(rover_learner_set_progress(l, with_fn ? progress_callback : NULL, every, ctx->eval_episodes,
                                                ctx));
    if (rc != ROVER_OK) {
        FZ_CHECK(!l || (with_fn && every == 0) || ctx->eval_episodes > ROVER_MAX_EPISODES, "set_progress refused");
        free(ctx);
        return;
    }
    free(w->lctx[i]);
    w->lctx[i] = ctx;
}

static void op_learner_run(world *w, input *in) {
    int i = slot(in);
    rover_learner *l = i < NS ? w->lrn[i] : NULL;
    double cost = i < NS ? w->lcost[i] : 1;
    uint64_t episodes;
    switch (u8(in) % 8) {
        case 0: episodes = 0; break;
        case 1: episodes = ROVER_MAX_EPISODES + 1; break;
        default: episodes = 1 + u8(in) % 6; break;
    }
    uint64_t before = 0;
    if (l) rover_learner_episodes(l, &before);
    double extra = 1.0;
    if (l && w->lctx[i] && w->lctx[i]->eval_episodes <= 2) extra += (double)w->lctx[i]->eval_episodes;
    if (l && episodes >= 1 && episodes <= ROVER_MAX_EPISODES && !afford(w, cost * extra, episodes)) return;
    if (l && w->lctx[i]) {
        w->lctx[i]->calls = 0;
        w->lctx[i]->last_done = before;
    }
    int rc = FZ_CALL(rover_learner_run(l, episodes));
    if (!l) return;
    uint64_t after = 0;
    FZ_CALL(rover_learner_episodes(l, &after));
    if (rc == ROVER_OK) {
        FZ_CHECK(before <= UINT64_MAX - episodes && after == before + episodes, "run of %llu from %llu ended at %llu",
                 (unsigned long long)episodes, (unsigned long long)before, (unsigned long long)after);
    } else if (rc == ROVER_E_CANCELLED) {
        FZ_CHECK(after > before && after <= before + episodes, "cancelled run count");
    } else {
        FZ_CHECK(after == before, "a refused run changed the count");
    }
}

static void op_learner_query(world *w, input *in) {
    rover_learner *l = PICK(w, lrn, in);
    size_t states = 0;
    if (FZ_CALL(rover_learner_state_count(l, &states)) != ROVER_OK) return;
    size_t n = 2 * states;
    double *q = (double *)malloc((n + 1) * sizeof *q);
    uint64_t *v = (uint64_t *)malloc((n + 1) * sizeof *v);
    uint8_t k = u8(in);
    size_t len = k % 4 == 0 ? n - 1 : (k % 4 == 1 ? n + 1 : n);
    int rc = FZ_CALL(rover_learner_q(l, q, len));
    FZ_CHECK((rc == ROVER_OK) == (len >= n), "q with len %zu of %zu", len, n);
    rc = FZ_CALL(rover_learner_visits(l, v, len));
    FZ_CHECK((rc == ROVER_OK) == (len >= n), "visits with len %zu of %zu", len, n);
    if (u8(in) & 1) {
        FZ_CALL(rover_learner_q(l, q, n));
        for (size_t j = 0; j < n && in->n; j += 1 + u8(in) % 16) q[j] = edge_double(in);
        double *before = (double *)malloc(n * sizeof *before);
        FZ_CALL(rover_learner_q(l, before, n));
        rc = FZ_CALL(rover_learner_set_q(l, q, u8(in) % 4 ? n : len));
        double *after = (double *)malloc(n * sizeof *after);
        FZ_CALL(rover_learner_q(l, after, n));
        if (rc == ROVER_OK) FZ_CHECK(memcmp(after, q, n * sizeof *q) == 0, "set_q did not take");
        else FZ_CHECK(memcmp(after, before, n * sizeof *q) == 0, "a refused set_q changed Q");
        free(before);
        free(after);
    }
    free(q);
    free(v);
    rover_policy *p = NULL;
    if (FZ_CALL(rover_learner_policy(l, &p)) == ROVER_OK) {
        int i = slot(in);
        if (i < NS) put_policy(w, i, p, NULL);
        else rover_policy_destroy(p);
    }
}

static void op_learner_save(world *w, input *in) {
    rover_learner *l = PICK(w, lrn, in);
    size_t states = 0;
    if (l) rover_learner_state_count(l, &states);
    if (states > 100000 && !afford(w, (double)states * 20, 1)) return; /* JSON of a big table is slow */
    int rc = FZ_CALL(rover_learner_save(l, path_arg(in)));
    if (rc == ROVER_OK) w->saved_kind = "learner";
}

static void op_batch_create(world *w, input *in) {
    static char sentinel;
    int i = slot(in);
    rover_batch *b = (rover_batch *)&sentinel;
    const rover_model *m = PICK(w, model, in);
    const rover_abstraction *a = u8(in) & 1 ? PICK(w, abs, in) : NULL;
    size_t n;
    switch (u8(in) % 8) {
        case 0: n = 0; break;
        case 1: n = ROVER_MAX_BATCH + 1; break;
        case 2: n = SIZE_MAX; break;
        default: n = 1 + u8(in) % 8; break;
    }
    int mode = (int)(u8(in) % 4) - 1;
    int rc = FZ_CALL(rover_batch_create(i < NS ? &b : NULL, m, a, n, mode));
    if (rc != ROVER_OK) {
        FZ_CHECK(b == (rover_batch *)&sentinel, "batch out written on failure");
        return;
    }
    FZ_CHECK(n >= 1 && n <= 8 && (mode == 0 || mode == 1), "batch accepted n = %zu, mode = %d", n, mode);
    size_t size = 0;
    FZ_CHECK(FZ_CALL(rover_batch_size(b, &size)) == ROVER_OK && size == n, "batch size");
    rover_batch_destroy(w->batch[i]);
    w->batch[i] = b;
    w->batch_n[i] = n;
    w->batch_has_abs[i] = a != NULL;
    memset(w->batch_pending[i], 0, sizeof w->batch_pending[i]);
}

static void op_batch_reset(world *w, input *in) {
    int i = slot(in);
    rover_batch *b = i < NS ? w->batch[i] : NULL;
    size_t n = b ? w->batch_n[i] : 1;
    double obs[8 * ROVER_OBS_SIZE];
    int64_t abs_states[8];
    uint8_t outs = u8(in);
    size_t obs_len = outs & 2 ? n * ROVER_OBS_SIZE - 1 : n * ROVER_OBS_SIZE;
    size_t abs_len = outs & 8 ? n - 1 : n;
    int rc = FZ_CALL(rover_batch_reset(b, edge_u64(in, 10), outs & 1 ? obs : NULL, obs_len,
                                       outs & 4 ? abs_states : NULL, abs_len));
    if (!b) return;
    int expect = !((outs & 1) && (outs & 2)) && !((outs & 4) && ((outs & 8) || !w->batch_has_abs[i]));
    FZ_CHECK((rc == ROVER_OK) == expect, "batch_reset returned %s", rover_status_name(rc));
    if (rc == ROVER_OK) memset(w->batch_pending[i], 0, sizeof w->batch_pending[i]);
}

static void op_batch_step(world *w, input *in) {
    int i = slot(in);
    rover_batch *b = i < NS ? w->batch[i] : NULL;
    size_t n = b ? w->batch_n[i] : 1;
    int32_t actions[9];
    for (size_t k = 0; k < 9; ++k) actions[k] = u8(in) % 16 == 15 ? (int32_t)u32(in) : (int32_t)(u8(in) % 4);
    uint8_t outs = u8(in);
    size_t nn = outs % 16 == 15 ? n + 1 : (outs % 16 == 14 ? n - 1 : n);
    double obs[8 * ROVER_OBS_SIZE], rewards[8], returns[8];
    int64_t abs_states[8];
    uint8_t term[8];
    memset(term, 7, sizeof term);
    int rc = FZ_CALL(rover_batch_step(b, u8(in) % 16 ? actions : NULL, nn, outs & 16 ? obs : NULL,
                                      outs & 32 ? abs_states : NULL, outs & 64 ? rewards : NULL,
                                      outs & 128 ? term : NULL, returns));
    if (!b || rc != ROVER_OK) return;
    for (size_t k = 0; k < n; ++k) {
        if (outs & 64) {
            FZ_CHECK(isfinite(rewards[k]) && rewards[k] >= 0, "batch reward %g", rewards[k]);
            if (w->batch_pending[i][k]) FZ_CHECK(rewards[k] == 0, "autoreset step rewarded %g", rewards[k]);
        }
        FZ_CHECK(isfinite(returns[k]) && returns[k] >= 0, "episode return %g", returns[k]);
        if (outs & 128) {
            FZ_CHECK(term[k] == 0 || term[k] == 1, "terminated[%zu] = %u", k, term[k]);
            if (w->batch_pending[i][k]) FZ_CHECK(term[k] == 0, "terminated right after an autoreset");
            w->batch_pending[i][k] = term[k];
        } else {
            w->batch_pending[i][k] = 0; /* unknown; skip the next check */
        }
        if (outs & 32) FZ_CHECK(abs_states[k] >= 0, "abstract state %lld", (long long)abs_states[k]);
    }
}

static rover_summary summary_arg(input *in) {
    rover_summary s;
    s.episodes = edge_u64(in, 6);
    s.mean = edge_double(in);
    s.sd = edge_double(in);
    s.se = edge_double(in);
    s.min = edge_double(in);
    s.max = edge_double(in);
    return s;
}

static void op_stats(world *w, input *in) {
    double a[8], b[8];
    size_t na = u8(in) % 9, nb = u8(in) % 9;
    for (size_t k = 0; k < 8; ++k) {
        a[k] = u8(in) & 1 ? edge_double(in) : (double)(u8(in) % 4);
        b[k] = u8(in) & 1 ? edge_double(in) : (double)(u8(in) % 4);
    }
    int kind = (int)(u8(in) % 4) - 1;
    double conf = u8(in) & 1 ? edge_double(in) : 0.95;
    rover_ttest_result r;
    rover_summary s, sa = summary_arg(in), sb = summary_arg(in);
    double lo, hi, pv;
    switch (u8(in) % 6) {
        case 0:
            if (FZ_CALL(rover_summarize(u8(in) % 8 ? a : NULL, na, &s)) == ROVER_OK) check_value_summary(&s, a, na);
            break;
        case 1:
            if (FZ_CALL(rover_ttest(a, na, b, nb, kind, conf, &r)) == ROVER_OK) {
                FZ_CHECK(!(r.p_value < 0) && !(r.p_value > 1), "p = %g", r.p_value);
            }
            break;
        case 2:
            if (FZ_CALL(rover_ttest_summary(&sa, &sb, kind, conf, &r)) == ROVER_OK) {
                FZ_CHECK(!(r.p_value < 0) && !(r.p_value > 1), "p = %g", r.p_value);
            }
            break;
        case 3: FZ_CALL(rover_mean_ci(&sa, conf, &lo, u8(in) % 8 ? &hi : NULL)); break;
        case 4: {
            double t = edge_double(in);
            double df = edge_double(in);
            if (FZ_CALL(rover_t_two_sided_p(t, df, &pv)) == ROVER_OK) {
                FZ_CHECK(!(pv < 0) && !(pv > 1), "p = %g", pv);
            }
            break;
        }
        default: {
            const rover_model *m = PICK(w, model, in);
            const rover_policy *pa = PICK(w, pol, in);
            const rover_policy *pb = PICK(w, pol, in);
            double cost = episode_cost(m);
            uint64_t episodes = episodes_arg(in, cost);
            uint32_t threads = threads_arg(in);
            if (episodes >= 1 && episodes <= ROVER_MAX_EPISODES && !afford(w, cost, 2 * episodes)) break;
            uint64_t seed = edge_u64(in, 5);
            FZ_CALL(rover_compare(m, pa, pb, episodes, seed, threads, kind, &r));
            break;
        }
    }
}

static void op_misc(input *in) {
    const char *name = rover_status_name((int)u32(in));
    FZ_CHECK(name && name[0], "status name");
    FZ_CHECK(rover_last_error() != NULL, "last error NULL");
    FZ_CHECK(rover_version_string() && rover_version_string()[0], "version string");
    FZ_CHECK(rover_version_number() == ROVER_VERSION_NUMBER && rover_abi_version() == ROVER_ABI_VERSION, "versions");
    uint32_t abi = u8(in) & 1 ? ROVER_ABI_VERSION : u32(in), ver = u8(in) & 1 ? ROVER_VERSION_NUMBER : u32(in);
    int rc = FZ_CALL(rover_check_version(abi, ver));
    FZ_CHECK((rc == ROVER_OK) == (abi == ROVER_ABI_VERSION && ver <= ROVER_VERSION_NUMBER), "check_version");
    size_t idx = u8(in) & 1 ? (size_t)u64(in) : u8(in) % 40;
    const char *pn = NULL, *unit = NULL;
    double lo, hi;
    int integer;
    uint8_t outs = u8(in);
    rc = FZ_CALL(rover_model_param_info(idx, outs & 1 ? &pn : NULL, outs & 2 ? &unit : NULL, outs & 4 ? &lo : NULL,
                                        outs & 8 ? &hi : NULL, &integer));
    FZ_CHECK((rc == ROVER_OK) == (idx < rover_model_param_count()), "param_info %zu", idx);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    input in = {data, size};
    world w;
    memset(&w, 0, sizeof w);
    w.budget = STEP_BUDGET;
    for (int ops = 0; ops < MAX_OPS && in.n > 0; ++ops) {
        uint8_t op = u8(&in);
        switch (op % 34) {
            case 0: op_model(&w, &in, 0); break;
            case 1: op_model(&w, &in, 1); break;
            case 2: op_model(&w, &in, 2); break;
            case 3: op_model(&w, &in, 3); break;
            case 4:
            case 5: op_model_set(&w, &in); break;
            case 6: op_model_query(&w, &in); break;
            case 7: op_model_save(&w, &in); break;
            case 8: {
                int i = slot(&in);
                if (i < NS) {
                    rover_model_destroy(w.model[i]);
                    w.model[i] = NULL;
                } else {
                    rover_model_destroy(NULL);
                }
                break;
            }
            case 9: op_sim_create(&w, &in); break;
            case 10: op_sim_reset(&w, &in); break;
            case 11: op_sim_act(&w, &in, 0); break;
            case 12: op_sim_act(&w, &in, 1); break;
            case 13: op_sim_act(&w, &in, 2); break;
            case 14: op_sim_observe(&w, &in); break;
            case 15: op_abs_create(&w, &in); break;
            case 16: op_abs_query(&w, &in); break;
            case 17: op_policy_create(&w, &in, 0); break;
            case 18: op_policy_create(&w, &in, 1); break;
            case 19: op_policy_create(&w, &in, 2); break;
            case 20: op_policy_query(&w, &in); break;
            case 21: op_evaluate(&w, &in); break;
            case 22: op_policy_file(&w, &in); break;
            case 23: op_learner_create(&w, &in); break;
            case 24: op_learner_settings(&w, &in); break;
            case 25: op_learner_run(&w, &in); break;
            case 26: op_learner_query(&w, &in); break;
            case 27: op_learner_save(&w, &in); break;
            case 28: op_batch_create(&w, &in); break;
            case 29: op_batch_reset(&w, &in); break;
            case 30: op_batch_step(&w, &in); break;
            case 31: op_stats(&w, &in); break;
            case 32: op_misc(&in); break;
            default: { /* destroy something */
                int i = slot(&in);
                if (i == NS) break;
                switch (u8(&in) % 5) {
                    case 0: rover_sim_destroy(w.sim[i]); w.sim[i] = NULL; break;
                    case 1: rover_abstraction_destroy(w.abs[i]); w.abs[i] = NULL; break;
                    case 2: destroy_policy(&w, i); break;
                    case 3: destroy_learner(&w, i); break;
                    default: rover_batch_destroy(w.batch[i]); w.batch[i] = NULL; break;
                }
                break;
            }
        }
    }
    for (int i = 0; i < NS; ++i) {
        rover_model_destroy(w.model[i]);
        rover_sim_destroy(w.sim[i]);
        rover_abstraction_destroy(w.abs[i]);
        destroy_policy(&w, i);
        destroy_learner(&w, i);
        rover_batch_destroy(w.batch[i]);
    }
    fz_rm_dir_contents();
    return 0;
}
