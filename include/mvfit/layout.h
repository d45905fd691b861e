/*
 * mvfit/layout.h - (being written; see the issue tracker).
 */
#ifndef MVFIT_LAYOUT_H
#define MVFIT_LAYOUT_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_LAYOUT_H */
