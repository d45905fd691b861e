/*
 * mvfit/triangulate.h - (being written; see the issue tracker).
 */
#ifndef MVFIT_TRIANGULATE_H
#define MVFIT_TRIANGULATE_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_TRIANGULATE_H */
