/*
 * mvfit/camera.h - (being written; see the issue tracker).
 */
#ifndef MVFIT_CAMERA_H
#define MVFIT_CAMERA_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_CAMERA_H */
