// mvfit model info | export | convert
#include <cstdio>
#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "util.hpp"

namespace mvcli {

namespace {

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

int run_model_info(const ModelArgs& a) {
  ModelPtr model = load_model(a.model);
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  check(mvfit_model_get_info(model.get(), &info), kInternal, "model info");
  const char* name = nullptr;
  check(mvfit_model_name(model.get(), &name), kInternal, "model name");
  std::printf("model:      %s%s\n", name, a.model.empty() ? " (embedded default)" : "");
  std::printf("vertices:   %d\nfaces:      %d\njoints:     %d\nbetas:      %d\n", info.num_vertices,
              info.num_faces, info.num_joints, info.num_betas);
  std::printf("rest height %.3f m, bounds [%.3f %.3f %.3f] .. [%.3f %.3f %.3f]\n", info.rest_height,
              info.rest_min[0], info.rest_min[1], info.rest_min[2], info.rest_max[0],
              info.rest_max[1], info.rest_max[2]);
  std::printf("landmarks:  %d\n", info.num_landmarks);
  for (int i = 0; i < info.num_landmarks; ++i) {
    const char* ln = nullptr;
    int32_t v = -1;
    check(mvfit_model_landmark_name(model.get(), i, &ln), kInternal, "landmark");
    check(mvfit_model_landmark_vertex(model.get(), i, &v), kInternal, "landmark");
    std::printf("  %-16s vertex %d\n", ln, v);
  }
  std::printf("layouts:   ");
  for (uint32_t i = 0; mvfit_layout_builtin_name(i); ++i) std::printf(" %s", mvfit_layout_builtin_name(i));
  std::printf("\n");
  return kOk;
}

int run_model_export(const ModelArgs& args) {
  ModelArgs a = args;
  a.output = file_output(a.output, a.legacy_output, a.force, "model export");
  std::string ext = extension(a.output);
  if (ext != ".npz" && ext != ".obj" && ext != ".ply" && ext != ".glb")
    die(kUsage, "--out " + a.output + ": unknown extension (use .npz, .obj, .ply or .glb)");
  ModelPtr model = load_model(a.model);
  if (ext == ".npz") {
    check(mvfit_model_save_npz(model.get(), a.output.c_str()), kOutput, "--out " + a.output);
  } else {
    // The rest (T) pose with the requested shape.
    int nv = mvfit_model_num_vertices(model.get());
    int nb = mvfit_model_num_betas(model.get());
    if (static_cast<int>(a.betas.size()) > nb)
      die(kUsage, "--betas: the model has only " + std::to_string(nb) + " shape directions");
    if (ext == ".glb") {
      std::vector<double> pose(3 * static_cast<size_t>(mvfit_model_num_joints(model.get())), 0.0), trans(3, 0.0);
      check(mvfit_glb_write_model(a.output.c_str(), model.get(), a.betas.data(), a.betas.size(),
                                  pose.data(), trans.data(), 1, nullptr),
            kOutput, "--out " + a.output);
    } else {
      std::vector<double> v(3 * static_cast<size_t>(nv));
      check(mvfit_model_forward(model.get(), a.betas.data(), a.betas.size(), nullptr, nullptr,
                                v.data(), v.size(), nullptr, 0),
            kInternal, "model forward");
      size_t nf = 0;
      check(mvfit_model_faces(model.get(), nullptr, 0, &nf), kInternal, "model faces");
      std::vector<int32_t> f(3 * nf);
      check(mvfit_model_faces(model.get(), f.data(), f.size(), &nf), kInternal, "model faces");
      check(mvfit_mesh_write(a.output.c_str(), ext == ".obj" ? MVFIT_MESH_OBJ : MVFIT_MESH_PLY,
                             v.data(), nv, f.data(), static_cast<uint32_t>(nf)),
            kOutput, "--out " + a.output);
    }
  }
  std::printf("wrote %s\n", a.output.c_str());
  return kOk;
}

// The official .pkl files need Python 2 and chumpy to read; their .npz is read
// everywhere (numpy, smplx, mvfit) and loads faster.
int run_model_convert(const ModelArgs& args) {
  ModelArgs a = args;
  a.output = file_output(a.output, a.legacy_output, a.force, "model convert");
  if (extension(a.output) != ".npz")
    die(kUsage, "--out " + a.output + ": model convert writes an .npz (for a mesh use `mvfit model export`)");
  ModelPtr model = load_model(a.model, "IN");
  check(mvfit_model_save_npz(model.get(), a.output.c_str()), kOutput, "--out " + a.output);
  std::printf("wrote %s: %d vertices, %d joints, %d shape directions, %d landmarks (from %s)\n", a.output.c_str(),
              mvfit_model_num_vertices(model.get()), mvfit_model_num_joints(model.get()),
              mvfit_model_num_betas(model.get()), mvfit_model_num_landmarks(model.get()), a.model.c_str());
  return kOk;
}

}  // namespace mvcli
