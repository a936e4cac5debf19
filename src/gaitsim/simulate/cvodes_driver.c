/* SUNDIALS CVODES driven directly on the compiled model's dae and newton (simulate/direct.py).

   The same BDF method, tolerances, step bound and output times as CasADi's CVODES interface;
   three things differ, all in the Newton iteration only (the error test keeps the accuracy):
   - the Newton matrix is set up with M left in.  CVODES's matrix is A = I - g J with
     J = [[0, I], M^-1 [K, D]] (dynamics/newton.py); the driver keeps its lower rows times M,
     [[I, -g I], [-g K, M - g D]], and multiplies the right-hand side's lower half by M, which
     gives the same solution without a solve with M when the Jacobian is evaluated;
   - the Newton system is solved by its Schur complement: eliminating the first block row of
     [[I, -g I], [A21, A22]] leaves S x2 = M b2 - A21 b1, S = A22 + g A21 (n/2 square), and
     x1 = b1 + g x2: one LU of half the size, an eighth of the work.  The matrices CVODES keeps
     are stored so (Block below): the two scalars of the upper blocks, the lower half and M;
   - CVODES's own Jacobian reuse decides when to evaluate J again, at most every `jac_every`
     steps, where CasADi evaluates it at every linear-solver setup; and it sets the Newton
     matrix up again at most every `setup_every` steps (its msbp).
   The outputs (the model's output function) are evaluated here at each sample, as CasADi's
   path evaluates them after the chunk, on a second thread while CVODES goes on (Sampler
   below), so that their share of a walk's time (docs/model.md) leaves the integrator's path.
   Written for SUNDIALS 6 and 7. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>

/* LAPACK's LU, about twice as fast as SUNDIALS's dense one on the 21 x 21 Schur matrix */
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *piv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a,
                    const int *lda, const int *piv, double *b, const int *ldb, int *info);

typedef long long int cint; /* casadi_int */
typedef int (*cfun)(const double **arg, double **res, cint *iw, double *w, int mem);
typedef int (*cwork)(cint *sz_arg, cint *sz_res, cint *sz_iw, cint *sz_w);
typedef const cint *(*csparsity)(cint i);

typedef struct {
  cfun dae, newton;
  const double *p;
  const double **arg;     /* work arrays sized by the functions' own work queries */
  double **res;
  cint *iw;
  double *w;
  int n_arg, n_res;
  double *nz[2];          /* newton's outputs' nonzeros: M, [K, D] */
  const cint *sp[2];      /* their sparsity, CasADi's compressed form (dense below) */
  double t_rhs, t_jac;    /* seconds spent in each */
  long n_rhs, n_jac;
} Model;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void clear(Model *m) {
  int i;
  for (i = 0; i < m->n_arg; i++) m->arg[i] = 0;
  for (i = 0; i < m->n_res; i++) m->res[i] = 0;
}

/* A matrix X = [[d I, u I], M^-1 L] kept as d, u, L (the lower h x 2h half, column-major) and
   M (h x h, column-major), the shape of J and of A = I - g J: CVODES copies, zeroes and scales
   its matrices at every linear-solver setup, and these operations touch half the numbers a
   dense matrix has.  M is the mass matrix at the last Jacobian: the identity's lower rows are
   M^-1 M, so adding I adds M to L's right half; zeroing X zeroes L and keeps M. */
typedef struct { sunindextype h; sunrealtype d, u, *low, *mass; } Block;
#define BLOCK(A) ((Block *)(A)->content)

static SUNMatrix block_new(sunindextype h, SUNContext ctx);
static SUNMatrix_ID block_id(SUNMatrix A) { (void)A; return SUNMATRIX_CUSTOM; }
static SUNMatrix block_clone(SUNMatrix A) { return block_new(BLOCK(A)->h, A->sunctx); }

static void block_destroy(SUNMatrix A) {
  if (A->content) { free(BLOCK(A)->low); free(BLOCK(A)->mass); free(A->content); }
  A->content = NULL;
  SUNMatFreeEmpty(A);
}

static int block_zero(SUNMatrix A) {
  Block *b = BLOCK(A);
  b->d = b->u = 0.0;
  memset(b->low, 0, 2 * b->h * b->h * sizeof(sunrealtype));
  return 0;
}

static int block_copy(SUNMatrix A, SUNMatrix B) { /* B = A */
  Block *a = BLOCK(A), *b = BLOCK(B);
  b->d = a->d; b->u = a->u;
  memcpy(b->low, a->low, 2 * a->h * a->h * sizeof(sunrealtype));
  memcpy(b->mass, a->mass, a->h * a->h * sizeof(sunrealtype));
  return 0;
}

static int block_scaleaddi(sunrealtype c, SUNMatrix A) { /* A = c A + I */
  Block *b = BLOCK(A);
  sunindextype i, h = b->h;
  b->d = c * b->d + 1.0; b->u *= c;
  for (i = 0; i < 2 * h * h; i++) b->low[i] *= c;
  for (i = 0; i < h * h; i++) b->low[h * h + i] += b->mass[i];
  return 0;
}

static SUNMatrix block_new(sunindextype h, SUNContext ctx) {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  Block *b = (Block *)malloc(sizeof *b);
  b->h = h; b->d = b->u = 0.0;
  b->low = (sunrealtype *)calloc(2 * h * h, sizeof(sunrealtype));
  b->mass = (sunrealtype *)calloc(h * h, sizeof(sunrealtype));
  A->content = b;
  A->ops->getid = block_id; A->ops->clone = block_clone; A->ops->destroy = block_destroy;
  A->ops->zero = block_zero; A->ops->copy = block_copy; A->ops->scaleaddi = block_scaleaddi;
  return A;
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  Model *m = (Model *)user;
  double tt = t, start = now(), *f = N_VGetArrayPointer(ydot);
  sunindextype i, n = N_VGetLength(ydot);
  int flag;
  clear(m);
  m->arg[0] = &tt; m->arg[1] = N_VGetArrayPointer(y); m->arg[3] = m->p;
  m->res[0] = f;
  flag = m->dae(m->arg, m->res, m->iw, m->w, 0);
  m->t_rhs += now() - start; m->n_rhs++;
  if (flag) return -1;
  for (i = 0; i < n; i++)
    if (!isfinite(f[i])) return 1; /* recoverable: CVODES retries with a smaller step */
  return 0;
}

/* CasADi's compressed sparsity: nrow, ncol, then 1 where dense (a colind starts with 0),
   else colind[ncol + 1] and row[nnz]. */
static int dense(const cint *sp) { return sp[2] == 1; }
static cint nonzeros(const cint *sp) { return dense(sp) ? sp[0] * sp[1] : sp[2 + sp[1]]; }

/* A newton output's nonzeros (sparsity sp) as the whole column-major nrow x ncol array out. */
static void scatter(const cint *sp, const double *nz, double *out) {
  cint c, k, nrow = sp[0], ncol = sp[1];
  const cint *colind = sp + 2, *row = sp + 2 + ncol + 1;
  if (dense(sp)) { memcpy(out, nz, nrow * ncol * sizeof(double)); return; }
  memset(out, 0, nrow * ncol * sizeof(double));
  for (c = 0; c < ncol; c++)
    for (k = colind[c]; k < colind[c + 1]; k++) out[c * nrow + row[k]] = nz[k];
}

/* J into a Block: [[0, I], M^-1 [K, D]] from newton's M and [K, D]. */
static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
               N_Vector t1, N_Vector t2, N_Vector t3) {
  Model *m = (Model *)user;
  Block *b = BLOCK(J);
  double tt = t, start = now();
  (void)fy; (void)t1; (void)t2; (void)t3;
  clear(m);
  m->arg[0] = &tt; m->arg[1] = N_VGetArrayPointer(y); m->arg[2] = m->p;
  m->res[0] = m->nz[0]; m->res[1] = m->nz[1];
  if (m->newton(m->arg, m->res, m->iw, m->w, 0)) return -1;
  b->d = 0.0; b->u = 1.0;
  scatter(m->sp[0], m->nz[0], b->mass);
  scatter(m->sp[1], m->nz[1], b->low);
  m->t_jac += now() - start; m->n_jac++;
  return 0;
}

/* The Schur-complement linear solver (above), on a Block A = [[d I, u I], M^-1 [A21, A22]]:
   S = A22 - (u / d) A21, S x2 = M b2 - A21 b1 / d, x1 = (b1 - u x2) / d. */
typedef struct { int h; sunrealtype *s; int *piv; sunrealtype *r; } Schur; /* s: column-major */

static SUNLinearSolver_Type schur_type(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_DIRECT; }
static SUNLinearSolver_ID schur_id(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_CUSTOM; }

static int schur_setup(SUNLinearSolver LS, SUNMatrix A) {
  Schur *c = (Schur *)LS->content;
  Block *a = BLOCK(A);
  int h = c->h, i, j, info;
  sunrealtype r = a->u / a->d;
  for (j = 0; j < h; j++)
    for (i = 0; i < h; i++) c->s[j * h + i] = a->low[(h + j) * h + i] - r * a->low[j * h + i];
  dgetrf_(&h, &h, c->s, &h, c->piv, &info);
  return info ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int schur_solve(SUNLinearSolver LS, SUNMatrix A, N_Vector x, N_Vector b,
                       sunrealtype tol) {
  Schur *c = (Schur *)LS->content;
  Block *a = BLOCK(A);
  int h = c->h, i, j, one = 1, info;
  sunrealtype *xs = N_VGetArrayPointer(x), *bs = N_VGetArrayPointer(b);
  (void)tol;
  for (i = 0; i < h; i++) c->r[i] = 0.0;
  for (j = 0; j < h; j++) {
    sunrealtype bj = bs[j] / a->d, b2 = bs[h + j];
    const sunrealtype *col = a->low + j * h, *mass = a->mass + j * h;
    for (i = 0; i < h; i++) c->r[i] += mass[i] * b2 - col[i] * bj;
  }
  dgetrs_("N", &h, &one, c->s, &h, c->piv, c->r, &h, &info);
  for (i = 0; i < h; i++) { xs[h + i] = c->r[i]; xs[i] = (bs[i] - a->u * c->r[i]) / a->d; }
  return SUNLS_SUCCESS;
}

static int schur_free(SUNLinearSolver LS) {
  Schur *c = (Schur *)LS->content;
  if (c) { free(c->s); free(c->piv); free(c->r); free(c); }
  LS->content = NULL;
  SUNLinSolFreeEmpty(LS);
  return 0;
}

static SUNLinearSolver schur_solver(sunindextype n, SUNContext ctx) {
  SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
  Schur *c = (Schur *)malloc(sizeof *c);
  c->h = (int)(n / 2);
  c->s = (sunrealtype *)malloc((size_t)c->h * c->h * sizeof(sunrealtype));
  c->piv = (int *)malloc(c->h * sizeof(int));
  c->r = (sunrealtype *)malloc(c->h * sizeof(sunrealtype));
  LS->content = c;
  LS->ops->gettype = schur_type; LS->ops->getid = schur_id;
  LS->ops->setup = schur_setup; LS->ops->solve = schur_solve; LS->ops->free = schur_free;
  return LS;
}

#if SUNDIALS_VERSION_MAJOR < 7
static void silent(int code, const char *module, const char *function, char *msg, void *data) {
  (void)code; (void)module; (void)function; (void)msg; (void)data; /* the flag says it */
}
#endif

static cint largest(cint a, cint b) { return a > b ? a : b; }

#define OUTPUTS_FAILED -100 /* not a CVODES flag: the output function failed */
#define BATCH 16 /* samples the integrator gets ahead before it wakes the sampler */

/* The outputs at the samples, evaluated on a thread of their own behind the integrator: it
   stores sample k's state and counts it produced; the sampler evaluates every produced sample
   into y_out, in order, with work arrays of its own. */
typedef struct {
  cfun outputs;
  const double *p, *x;    /* the parameters; the samples' states, n a row */
  double *y_out, dt;      /* the outputs, n_y a row; the samples' spacing */
  int n, n_y;
  const double **arg;
  double **res;
  cint *iw;
  double *w;
  pthread_mutex_t lock;
  pthread_cond_t more;
  int produced, done, finished, failed; /* failed: 1 + the sample whose outputs failed */
  double seconds;         /* in the output function */
} Sampler;

/* The outputs of sample k into y_out's k-th row; nonzero where the output function failed. */
static int evaluate(Sampler *s, int k) {
  double t = s->dt * (k + 1), start = now();
  int flag;
  s->arg[0] = &t; s->arg[1] = s->x + (size_t)k * s->n; s->arg[2] = s->p;
  s->res[0] = s->y_out + (size_t)k * s->n_y;
  flag = s->outputs(s->arg, s->res, s->iw, s->w, 0);
  s->seconds += now() - start;
  return flag;
}

static void *sampler_run(void *data) {
  Sampler *s = (Sampler *)data;
  for (;;) {
    int k, upto;
    pthread_mutex_lock(&s->lock);
    while (s->done == s->produced && !s->finished) pthread_cond_wait(&s->more, &s->lock);
    upto = s->produced;
    pthread_mutex_unlock(&s->lock);
    if (s->done == upto) return NULL; /* finished, and every sample done */
    for (k = s->done; k < upto; k++) {
      if (evaluate(s, k)) {
        pthread_mutex_lock(&s->lock);
        s->failed = k + 1; s->done = k;
        pthread_mutex_unlock(&s->lock);
        return NULL;
      }
    }
    pthread_mutex_lock(&s->lock);
    s->done = upto;
    pthread_mutex_unlock(&s->lock);
  }
}

/* Sample k's state is stored: the sampler may take it.  Returns 1 + the sample whose outputs
   failed, or 0. */
static int produced(Sampler *s, int k) {
  int failed;
  pthread_mutex_lock(&s->lock);
  s->produced = k + 1;
  if (s->produced - s->done >= BATCH) pthread_cond_signal(&s->more);
  failed = s->failed;
  pthread_mutex_unlock(&s->lock);
  return failed;
}

/* No more samples: wait for the sampler to finish them. */
static void drained(Sampler *s, pthread_t thread) {
  pthread_mutex_lock(&s->lock);
  s->finished = 1;
  pthread_cond_signal(&s->more);
  pthread_mutex_unlock(&s->lock);
  pthread_join(thread, NULL);
}

static int sampler_start(Sampler *s, pthread_t *thread, cfun outputs, cwork work,
                         const double *p, const double *x, double *y_out, double dt, int n,
                         int n_y) {
  cint a = 0, r = 0, iw = 0, w = 0;
  memset(s, 0, sizeof *s);
  work(&a, &r, &iw, &w);
  s->outputs = outputs; s->p = p; s->x = x; s->y_out = y_out; s->dt = dt;
  s->n = n; s->n_y = n_y;
  s->arg = (const double **)calloc(largest(a, 1), sizeof(double *));
  s->res = (double **)calloc(largest(r, 1), sizeof(double *));
  s->iw = (cint *)calloc(largest(iw, 1), sizeof(cint));
  s->w = (double *)calloc(largest(w, 1), sizeof(double));
  pthread_mutex_init(&s->lock, NULL);
  pthread_cond_init(&s->more, NULL);
  return pthread_create(thread, NULL, sampler_run, s);
}

static void sampler_free(Sampler *s) {
  pthread_mutex_destroy(&s->lock);
  pthread_cond_destroy(&s->more);
  free(s->arg); free(s->res); free(s->iw); free(s->w);
}

/* Integrate n_out samples dt apart from x0 at t = 0 (the chunk's start is in p).  out: n_out x
   n states; y_out: n_out x n_y outputs (outputs(t, x, p), the model's output function), or
   none where outputs is NULL; stats: steps, RHS evaluations, linear-solver setups, error-test
   failures, Newton iterations, Newton failures, Jacobians; seconds: in the RHS, in the
   Jacobian, waiting for the outputs at the end, and in the outputs on their thread.  Returns
   the samples reached with their outputs; *flag is the last CVode flag (0: all reached),
   *t_fail where it failed; a newton whose outputs are not n/2 x n/2 and n/2 x n fails at once
   with CV_LINIT_FAIL. */
int gs_integrate(cfun dae, cwork dae_work, cfun newton, cwork newton_work,
                 csparsity newton_sp, cfun outputs, cwork outputs_work, int n_y, int n,
                 const double *x0, const double *p, int n_out, double dt, double rtol,
                 double atol, double max_step, long max_steps, long jac_every,
                 long setup_every, double *out,
                 double *y_out, long *stats, double *seconds, int *flag, double *t_fail) {
  Model m;
  Sampler sampler;
  pthread_t thread;
  cint a[2] = {0}, r[2] = {0}, iw[2] = {0}, w[2] = {0};
  long v;
  int i, k, failed = 0, reached = 0, threaded = 0;
  double wait;
  sunrealtype t = 0.0;
  SUNContext ctx;
  memset(&m, 0, sizeof m);
  for (i = 0; i < 2; i++) {
    m.sp[i] = newton_sp(i);
    if (m.sp[i][0] != n / 2 || m.sp[i][1] != (i + 1) * (n / 2)) {
      *flag = CV_LINIT_FAIL; *t_fail = 0.0;
      return 0;
    }
  }
  dae_work(&a[0], &r[0], &iw[0], &w[0]);
  newton_work(&a[1], &r[1], &iw[1], &w[1]);
  m.dae = dae; m.newton = newton; m.p = p;
  m.n_arg = (int)largest(a[0], a[1]); m.n_res = (int)largest(r[0], r[1]);
  m.arg = (const double **)calloc(m.n_arg, sizeof(double *));
  m.res = (double **)calloc(m.n_res, sizeof(double *));
  m.iw = (cint *)calloc(largest(largest(iw[0], iw[1]), 1), sizeof(cint));
  m.w = (double *)calloc(largest(largest(w[0], w[1]), 1), sizeof(double));
  for (i = 0; i < 2; i++)
    m.nz[i] = (double *)calloc(largest(nonzeros(m.sp[i]), 1), sizeof(double));
#if SUNDIALS_VERSION_MAJOR >= 7
  SUNContext_Create(SUN_COMM_NULL, &ctx);
  SUNContext_ClearErrHandlers(ctx); /* the flag says it */
#else
  SUNContext_Create(NULL, &ctx);
#endif
  N_Vector y = N_VNew_Serial(n, ctx);
  N_VEnableFusedOps_Serial(y, 1); /* CVODES's vectors, cloned from y, combine in one pass */
  memcpy(N_VGetArrayPointer(y), x0, n * sizeof(double));
  void *mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
#if SUNDIALS_VERSION_MAJOR < 7
  CVodeSetErrHandlerFn(mem, silent, NULL);
#endif
  CVodeSStolerances(mem, rtol, atol);
  CVodeSetUserData(mem, &m);
  CVodeSetMaxStep(mem, max_step);
  CVodeSetMaxNumSteps(mem, max_steps);
  SUNMatrix A = block_new(n / 2, ctx);
  SUNLinearSolver LS = schur_solver(n, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetJacFn(mem, jac);
  CVodeSetJacEvalFrequency(mem, jac_every);
  CVodeSetLSetupFrequency(mem, setup_every);
  *flag = 0;
  if (outputs) threaded = sampler_start(&sampler, &thread, outputs, outputs_work, p, out, y_out,
                                       dt, n, n_y) == 0; /* no thread: evaluated here */
  for (k = 0; k < n_out && !failed; k++) {
    int f = CVode(mem, dt * (k + 1), y, &t, CV_NORMAL);
    if (f < 0) { *flag = f; *t_fail = t; break; }
    memcpy(out + (size_t)k * n, N_VGetArrayPointer(y), n * sizeof(double));
    if (threaded) failed = produced(&sampler, k);
    else if (outputs && evaluate(&sampler, k)) failed = k + 1;
    reached++;
  }
  wait = now();
  if (threaded) {
    drained(&sampler, thread);
    failed = sampler.failed;
    seconds[2] = now() - wait;
    seconds[3] = sampler.seconds;
  } else if (outputs) {
    seconds[2] = sampler.seconds; /* all on this thread */
  }
  if (outputs) sampler_free(&sampler);
  if (failed && failed - 1 <= reached) {
    reached = failed - 1; *flag = OUTPUTS_FAILED; *t_fail = dt * failed;
  }
  CVodeGetNumSteps(mem, &v); stats[0] = v;
  stats[1] = m.n_rhs;
  CVodeGetNumLinSolvSetups(mem, &v); stats[2] = v;
  CVodeGetNumErrTestFails(mem, &v); stats[3] = v;
  CVodeGetNumNonlinSolvIters(mem, &v); stats[4] = v;
  CVodeGetNumNonlinSolvConvFails(mem, &v); stats[5] = v;
  stats[6] = m.n_jac;
  seconds[0] = m.t_rhs; seconds[1] = m.t_jac;
  CVodeFree(&mem); SUNLinSolFree(LS); SUNMatDestroy(A); N_VDestroy(y); SUNContext_Free(&ctx);
  free(m.arg); free(m.res); free(m.iw); free(m.w); free(m.nz[0]); free(m.nz[1]);
  return reached;
}
