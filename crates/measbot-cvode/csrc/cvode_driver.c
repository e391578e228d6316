/* Benchmark reference only: drives SUNDIALS CVODE (BDF, Newton, dense LU, user Jacobian)
 * over one segment with a right-hand side supplied by Rust, sampling at given times. */
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sundials/sundials_context.h>

typedef int (*measbot_rhs)(double t, const double *y, double *ydot, void *user);
typedef int (*measbot_jac)(double t, const double *y, double *jac_colmajor, void *user);

struct cb { measbot_rhs rhs; measbot_jac jac; void *user; int n; };

static int f(realtype t, N_Vector y, N_Vector ydot, void *ud) {
  struct cb *c = (struct cb *)ud;
  return c->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), c->user);
}

static int jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy; (void)t1; (void)t2; (void)t3;
  struct cb *c = (struct cb *)ud;
  return c->jac(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J), c->user);
}

/* stats: steps, error test fails, rhs evals, jac evals, lin setups.
 * The caller (the Rust wrapper) checks n >= 1, y0[n], tout[nout] ascending in [t0, t1],
 * out[(nout + 1) * n] and stats[5]. Returns 0, a CVODE flag, or -100 (no context) / -101 (out of
 * memory) before any step. */
int measbot_cvode_solve(int n, measbot_rhs rhs, measbot_jac jacf, void *user, const double *y0, double t0, double t1,
                        int nout, const double *tout, double *out, double rtol, double atol, long *stats) {
  for (int i = 0; i < 5; i++) stats[i] = 0;
  if (n < 1 || nout < 0) return -22;
  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx) != 0) return -100;
  struct cb c = { rhs, jacf, user, n };
  N_Vector y = N_VNew_Serial(n, ctx);
  void *mem = y ? CVodeCreate(CV_BDF, ctx) : NULL;
  SUNMatrix A = mem ? SUNDenseMatrix(n, n, ctx) : NULL;
  SUNLinearSolver LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
  if (!LS) {
    if (A) SUNMatDestroy(A);
    if (mem) CVodeFree(&mem);
    if (y) N_VDestroy(y);
    SUNContext_Free(&ctx);
    return -101;
  }
  for (int i = 0; i < n; i++) NV_Ith_S(y, i) = y0[i];
  int flag = CVodeInit(mem, f, t0, y);
  if (!flag) flag = CVodeSStolerances(mem, rtol, atol);
  if (!flag) flag = CVodeSetUserData(mem, &c);
  if (!flag) flag = CVodeSetLinearSolver(mem, LS, A);
  if (!flag && jacf) flag = CVodeSetJacFn(mem, jac);
  if (!flag) flag = CVodeSetMaxNumSteps(mem, 10000000);
  if (!flag) flag = CVodeSetStopTime(mem, t1);
  realtype t = t0;
  for (int k = 0; k < nout && !flag; k++) {
    if (tout[k] <= t0) {
      for (int i = 0; i < n; i++) out[k * n + i] = y0[i];
      continue;
    }
    flag = CVode(mem, tout[k], y, &t, CV_NORMAL);
    if (flag == CV_TSTOP_RETURN) flag = 0;
    for (int i = 0; i < n; i++) out[k * n + i] = NV_Ith_S(y, i);
  }
  if (!flag && t < t1) {
    flag = CVode(mem, t1, y, &t, CV_NORMAL);
    if (flag == CV_TSTOP_RETURN) flag = 0;
  }
  long v;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) stats[0] = v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) stats[1] = v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) stats[2] = v;
  if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) stats[3] = v;
  if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) stats[4] = v;
  for (int i = 0; i < n; i++) out[nout * n + i] = NV_Ith_S(y, i); /* state at t1 */
  N_VDestroy(y);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  SUNContext_Free(&ctx);
  return flag;
}
