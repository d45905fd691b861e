/*
 * mvfit/model.h - (being written; see the issue tracker).
 */
#ifndef MVFIT_MODEL_H
#define MVFIT_MODEL_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_MODEL_H */
