/*
 * mvfit/fit.h - (being written; see the issue tracker).
 */
#ifndef MVFIT_FIT_H
#define MVFIT_FIT_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_FIT_H */
