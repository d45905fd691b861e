// Landmarks embedded in mesh triangles: SMPL-X's face embedding as smplx reads it
// (lmk_faces_idx, lmk_bary_coords, dynamic_lmk_*), and mvfit's own form of any
// triangle landmark (landmark_triangles, landmark_bary) written by save_model_npz.
#pragma once

#include <map>
#include <string>

#include "core/model/model.hpp"
#include "io/npz/npz.hpp"

namespace mvfit::io {

// The decoded arrays a model file may hold for triangle landmarks (null: absent).
struct LandmarkArrays {
  const NpyArray* triangles = nullptr;   // mvfit: landmark_triangles (L, 3)
  const NpyArray* bary = nullptr;        // mvfit: landmark_bary (L, 3)
  const NpyArray* lmk_faces = nullptr;   // SMPL-X: lmk_faces_idx (51,)
  const NpyArray* lmk_bary = nullptr;    // SMPL-X: lmk_bary_coords (51, 3)
  const NpyArray* dyn_faces = nullptr;   // SMPL-X: dynamic_lmk_faces_idx (R, 17)
  const NpyArray* dyn_bary = nullptr;    // SMPL-X: dynamic_lmk_bary_coords (R, 17, 3)
};

// Adds the triangle landmarks to `m`, whose faces and vertex landmarks are read.
// mvfit's keys give every landmark's triangle. SMPL-X's embedding adds the iBUG-68
// face points as landmarks face_17..face_67 (its 51 static points) and face_0..
// face_16 (the jaw contour: row 0 of the yaw-indexed dynamic table, the frontal
// head, which is the row smplx picks at zero head yaw), skipping names the file
// already has. lmk_faces_idx alone, without lmk_bary_coords, only marks an SMPL-X
// file (read_model's shapedirs split) and adds nothing. Throws Errc::shape,
// inval or missing naming `path` and the key.
void read_triangle_landmarks(Model& m, const LandmarkArrays& a, const std::string& path);

// The keys save_model_npz writes for a model with triangle landmarks (none when
// every landmark is a vertex).
void write_triangle_landmarks(const Model& m, std::map<std::string, NpyArray>& out);

}  // namespace mvfit::io
