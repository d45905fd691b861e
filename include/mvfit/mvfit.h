/*
 * mvfit/mvfit.h - the whole public C API of mvfit.
 *
 * mvfit fits an SMPL-family body model (pose, shape, translation) to multi-view
 * 2D keypoints: confidence-weighted triangulation, a bone-orientation pose stage,
 * then a shape+pose+translation stage, each solved with Ipopt.
 */
#ifndef MVFIT_MVFIT_H
#define MVFIT_MVFIT_H

#include "common.h"
#include "model.h"
#include "camera.h"
#include "layout.h"
#include "triangulate.h"
#include "keypoints.h"
#include "fit.h"
#include "take.h"
#include "export.h"
#include "offsets.h"
#include "multi.h"

#endif /* MVFIT_MVFIT_H */
