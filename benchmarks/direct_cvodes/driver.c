/* SUNDIALS CVODES called directly on gaitsim's generated dae and jac_dae (issue 15's question:
   is CasADi's interface the limit?).  The same BDF method, tolerances, step bound and output
   times as gaitsim's CasADi integrator; SUNDIALS's dense LU; the Jacobian evaluated when CVODES
   asks for it (every GS_MSBJ steps at most, CVODES's default 51), where CasADi evaluates it at
   every linear-solver setup.  Built and run by measure.py; needs libsundials-dev. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sundials/sundials_dense.h>

typedef long long int cint;
typedef int (*cfun)(const double **arg, double **res, cint *iw, double *w, int mem);
typedef int (*cwork)(cint *sz_arg, cint *sz_res, cint *sz_iw, cint *sz_w);
typedef const cint *(*csparsity)(cint i);

typedef struct {
  cfun dae, jac;
  const double *p;
  double t0;
  int n;
  const double *arg[16];
  double *res[32];
  cint *iw;
  double *w;
  double *jx;         /* the jac_ode_x block's nonzeros */
  const cint *jsp;    /* its sparsity: nrow, ncol, colind[ncol+1], row[nnz] */
  double *scratch;    /* jac_dae's other outputs (all empty) */
} Data;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  Data *d = (Data *)user;
  double tt = t;
  d->arg[0] = &tt; d->arg[1] = N_VGetArrayPointer(y); d->arg[2] = 0; d->arg[3] = d->p; d->arg[4] = 0;
  d->res[0] = N_VGetArrayPointer(ydot); d->res[1] = 0; d->res[2] = 0; d->res[3] = 0;
  return d->dae(d->arg, d->res, d->iw, d->w, 0) ? -1 : 0;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
               N_Vector t1, N_Vector t2, N_Vector t3) {
  Data *d = (Data *)user;
  double tt = t;
  int i, k;
  d->arg[0] = &tt; d->arg[1] = N_VGetArrayPointer(y); d->arg[2] = 0; d->arg[3] = d->p; d->arg[4] = 0;
  d->arg[5] = N_VGetArrayPointer(fy); d->arg[6] = 0; d->arg[7] = 0; d->arg[8] = 0;
  for (i = 0; i < 20; i++) d->res[i] = 0;
  d->res[1] = d->jx;
  if (d->jac(d->arg, d->res, d->iw, d->w, 0)) return -1;
  SUNMatZero(J);
  const cint ncol = d->jsp[1];
  const cint *colind = d->jsp + 2, *row = d->jsp + 2 + ncol + 1;
  for (i = 0; i < ncol; i++)
    for (k = colind[i]; k < colind[i + 1]; k++) SM_ELEMENT_D(J, row[k], i) = d->jx[k];
  return 0;
}

/* The Newton system by its Schur complement (GS_SCHUR=1): CVODES's matrix is
   A = I - gamma J with J = [[0, I], [Jq, Jv]] (newton.py), so A = [[I, -g I], [A21, A22]];
   eliminating the first block row leaves S x2 = b2 - A21 b1 with S = A22 + g A21 (n/2 square)
   and x1 = b1 + g x2: one LU of half the size instead of the whole. */
typedef struct { sunindextype h; double **s; sunindextype *piv; double *a21b1; } Schur;

static SUNLinearSolver_Type schur_type(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_DIRECT; }
static SUNLinearSolver_ID schur_id(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_CUSTOM; }

static int schur_setup(SUNLinearSolver LS, SUNMatrix A) {
  Schur *c = (Schur *)LS->content;
  sunindextype h = c->h, i, j;
  double g = -SM_ELEMENT_D(A, 0, h);
  for (j = 0; j < h; j++)
    for (i = 0; i < h; i++)
      c->s[j][i] = SM_ELEMENT_D(A, h + i, h + j) + g * SM_ELEMENT_D(A, h + i, j);
  return SUNDlsMat_denseGETRF(c->s, h, h, c->piv) ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int schur_solve(SUNLinearSolver LS, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol) {
  Schur *c = (Schur *)LS->content;
  sunindextype h = c->h, i, j;
  double g = -SM_ELEMENT_D(A, 0, h), *xb = N_VGetArrayPointer(x), *bb = N_VGetArrayPointer(b);
  (void)tol;
  for (i = 0; i < h; i++) {
    double r = bb[h + i];
    for (j = 0; j < h; j++) r -= SM_ELEMENT_D(A, h + i, j) * bb[j];
    c->a21b1[i] = r;
  }
  SUNDlsMat_denseGETRS(c->s, h, c->piv, c->a21b1);
  for (i = 0; i < h; i++) { xb[h + i] = c->a21b1[i]; xb[i] = bb[i] + g * c->a21b1[i]; }
  return SUNLS_SUCCESS;
}

static int schur_free(SUNLinearSolver LS) {
  Schur *c = (Schur *)LS->content;
  SUNDlsMat_destroyMat(c->s); free(c->piv); free(c->a21b1); free(c);
  LS->content = NULL; SUNLinSolFreeEmpty(LS);
  return 0;
}

static SUNLinearSolver schur_solver(sunindextype n, SUNContext ctx) {
  SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
  Schur *c = (Schur *)malloc(sizeof *c);
  c->h = n / 2; c->s = SUNDlsMat_newDenseMat(c->h, c->h);
  c->piv = (sunindextype *)malloc(c->h * sizeof(sunindextype));
  c->a21b1 = (double *)malloc(c->h * sizeof(double));
  LS->content = c;
  LS->ops->gettype = schur_type; LS->ops->getid = schur_id; LS->ops->setup = schur_setup;
  LS->ops->solve = schur_solve; LS->ops->free = schur_free;
  return LS;
}

/* Integrate n_out samples of dt from x0 (t = 0, the chunk's start in p); out: n_out x n.
   Returns the number of samples reached; *flag the last CVode flag; stats[7]. */
int gs_integrate(cfun dae, cwork dae_work, cfun jacf, cwork jac_work, csparsity jac_sp,
                 int n, const double *x0, const double *p, int n_out, double dt, double rtol,
                 double atol, double max_step, long max_steps, double *out, long *stats,
                 int *flag, double *t_fail) {
  Data d; memset(&d, 0, sizeof d);
  cint a1, r1, i1, w1, a2, r2, i2, w2;
  dae_work(&a1, &r1, &i1, &w1); jac_work(&a2, &r2, &i2, &w2);
  static cint iw[100000]; static double w[400000]; static double jx[4096];
  if (i1 > 100000 || i2 > 100000 || w1 > 400000 || w2 > 400000) { *flag = -100; return 0; }
  d.dae = dae; d.jac = jacf; d.p = p; d.n = n; d.iw = iw; d.w = w; d.jx = jx;
  d.jsp = jac_sp(1);
  SUNContext ctx; SUNContext_Create(NULL, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  memcpy(N_VGetArrayPointer(y), x0, n * sizeof(double));
  void *mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSStolerances(mem, rtol, atol);
  CVodeSetUserData(mem, &d);
  CVodeSetMaxStep(mem, max_step);
  CVodeSetMaxNumSteps(mem, max_steps);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  char *schur = getenv("GS_SCHUR");
  SUNLinearSolver LS = schur && *schur == '1' ? schur_solver(n, ctx) : SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetJacFn(mem, jac);
  { char *e = getenv("GS_MSBJ"); if (e) CVodeSetJacEvalFrequency(mem, strtol(e, 0, 10)); }
  int k, reached = 0; double t = 0.0;
  *flag = 0;
  for (k = 0; k < n_out; k++) {
    int f = CVode(mem, dt * (k + 1), y, &t, CV_NORMAL);
    if (f < 0) { *flag = f; *t_fail = t; break; }
    memcpy(out + (size_t)k * n, N_VGetArrayPointer(y), n * sizeof(double));
    reached++;
  }
  long v;
  CVodeGetNumSteps(mem, &v); stats[0] = v;
  CVodeGetNumRhsEvals(mem, &v); stats[1] = v;
  CVodeGetNumLinSolvSetups(mem, &v); stats[2] = v;
  CVodeGetNumErrTestFails(mem, &v); stats[3] = v;
  CVodeGetNumNonlinSolvIters(mem, &v); stats[4] = v;
  CVodeGetNumNonlinSolvConvFails(mem, &v); stats[5] = v;
  CVodeGetNumJacEvals(mem, &v); stats[6] = v;
  CVodeFree(&mem); SUNLinSolFree(LS); SUNMatDestroy(A); N_VDestroy(y); SUNContext_Free(&ctx);
  return reached;
}
