/* The argument sweep over every public C function (tests/sweep): each function
 * has an entry that calls it with NULL pointers, too-small buffers, NaN and
 * out-of-range values and checks the documented error code, that the thread's
 * last error holds the same code and a message from that function ("name: ..."),
 * and that nothing is written where the header says so. test_sweep.c checks
 * that the table names every function declared in include/mvfit/ (every *.h). */
#ifndef MVFIT_TESTS_SWEEP_H
#define MVFIT_TESTS_SWEEP_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

/* Valid handles every entry may use (made once by the group setup). */
typedef struct sweep_fixture {
  mvfit_model *model;            /* the default body */
  mvfit_rig *rig;                /* two cameras looking at the origin */
  mvfit_layout *layout;          /* BODY_25 */
  mvfit_fitter *fitter;          /* default model, the 24-joint layout */
  mvfit_fit_result *result;      /* a 3D fit of the model's own joints (24 keypoints) */
  double joints[72];             /* those joints */
  mvfit_keypoint_sequence *seq;  /* 2 views, 1 frame, 3 keypoints */
  mvfit_truth *truth;            /* 2 joints, 1 person "0", frame 0 */
  mvfit_joint_map *map;          /* built-in "shelf" */
  mvfit_offsets *offsets;        /* one joint offset, no layout */
  mvfit_take *take;              /* of `fitter`, 3D only, one frame (result) */
  mvfit_triangulator *tri;       /* of `rig` */
  mvfit_tracker *tracker;        /* of `rig` and `fitter`, confirming at once: frame 0 holds
                                    `joints` seen in both views, track 0 fitted */
  char dir[256];                 /* scratch folder with the files above */
} sweep_fixture;

typedef void (*sweep_fn)(const sweep_fixture *fx);

typedef struct sweep_entry {
  const char *name; /* the public function the entry sweeps */
  sweep_fn fn;
} sweep_entry;

/* One table per header area (sweep_*.c), each ended by {NULL, NULL}. */
extern const sweep_entry sweep_common[], sweep_model[], sweep_camera[], sweep_layout[],
    sweep_keypoints[], sweep_fit[], sweep_take[], sweep_export[], sweep_export_take[], sweep_offsets[],
    sweep_multi[], sweep_export_scene[];

/* The function the running entry sweeps (set by the runner). */
extern const char *sweep_current;

/* rc is `code`, the last error is `code` with a message "<sweep_current>: ...";
 * then the last error is cleared, so the next check sees only its own call. */
void sweep_check(int rc, int code, const char *call, int line);
#define EXPECT(call, code) sweep_check((call), (code), #call, __LINE__)
#define EXPECT_OK(call) sweep_check((call), MVFIT_OK, #call, __LINE__)

/* Adds the fixture tracker's frame (`joints` seen by both cameras) to t. */
int sweep_tracker_frame(const sweep_fixture *fx, mvfit_tracker *t);

/* "<scratch>/<rel>" (one of four rotating buffers). */
const char *sweep_path(const sweep_fixture *fx, const char *rel);

/* A buffer of n doubles set to a sentinel, and a check that it is untouched. */
void sweep_fill(double *buf, size_t n);
void sweep_untouched(const double *buf, size_t n, int line);
#define UNTOUCHED(buf, n) sweep_untouched((buf), (n), __LINE__)

#endif /* MVFIT_TESTS_SWEEP_H */
