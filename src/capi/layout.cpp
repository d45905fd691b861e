// C shim of mvfit/layout.h.
#include <cstddef>
#include <memory>
#include <string>

#include "capi/guard.hpp"
#include "capi/layout_handle.hpp"

namespace mvfit::capi {

mvfit_layout* make_layout_handle(Layout layout) {
  validate(layout);
  auto h = std::make_unique<mvfit_layout>();
  h->layout = std::move(layout);
  for (const Attachment& a : h->layout.attachments) {
    std::vector<mvfit_attach_term> terms;
    for (const AttachTerm& t : a.terms)
      terms.push_back({t.joint, 0, t.joint >= 0 ? nullptr : t.landmark.c_str(), t.coef});
    h->c_terms.push_back(std::move(terms));
  }
  return h.release();
}

}  // namespace mvfit::capi

namespace {

static_assert(sizeof(mvfit_attach_term) == 16 + sizeof(void*), "mvfit_attach_term layout");
static_assert(MVFIT_PART_BODY == static_cast<int>(mvfit::KeypointPart::body) &&
                  MVFIT_PART_LEFT_HAND == static_cast<int>(mvfit::KeypointPart::left_hand) &&
                  MVFIT_PART_RIGHT_HAND == static_cast<int>(mvfit::KeypointPart::right_hand) &&
                  MVFIT_PART_FACE == static_cast<int>(mvfit::KeypointPart::face),
              "mvfit_keypoint_part");
static_assert(sizeof(mvfit_attach_offset) == 32 && offsetof(mvfit_attach_offset, offset) == 8,
              "mvfit_attach_offset layout");

const mvfit::Layout& checked(const mvfit_layout* layout, uint32_t index) {
  const mvfit::Layout& l = mvfit::capi::layout_of(layout);
  if (index >= static_cast<uint32_t>(l.size()))
    mvfit::fail(mvfit::Errc::inval, "keypoint index " + std::to_string(index) +
                                        " out of range (layout '" + l.name + "' has " +
                                        std::to_string(l.size()) + " keypoints)");
  return l;
}

// Versions 1 (no offsets) and 2 are read; newer ones are unknown.
void check_desc_version(unsigned int version) {
  if (version < 1 || version > MVFIT_LAYOUT_DESC_VERSION)
    mvfit::fail(mvfit::Errc::version, "unsupported mvfit_layout_desc version " + std::to_string(version) +
                                          " (this library knows 1.." + std::to_string(MVFIT_LAYOUT_DESC_VERSION) + ")");
}

mvfit::Layout from_desc(const mvfit_layout_desc& d) {
  using mvfit::Errc;
  using mvfit::fail;
  check_desc_version(d.version);
  // Version 1 descriptions end before term_offsets.
  const mvfit_attach_offset* offsets = d.version >= 2 ? d.term_offsets : nullptr;
  if (d.num_keypoints == 0) fail(Errc::inval, "desc->num_keypoints must be > 0");
  MVFIT_CHECK_NOT_NULL(d.keypoint_names);
  MVFIT_CHECK_NOT_NULL(d.term_counts);
  MVFIT_CHECK_NOT_NULL(d.terms);
  if (d.num_edges > 0 && !d.edges) fail(Errc::inval, "desc->edges must not be NULL when num_edges > 0");
  mvfit::Layout l;
  l.name = d.name ? d.name : "custom";
  size_t next = 0;
  for (uint32_t k = 0; k < d.num_keypoints; ++k) {
    const std::string where = "keypoint " + std::to_string(k);
    if (!d.keypoint_names[k]) fail(Errc::inval, where + ": name is NULL");
    l.keypoints.emplace_back(d.keypoint_names[k]);
    l.weights.push_back(d.weights ? d.weights[k] : 1.0);
    if (d.term_counts[k] == 0) fail(Errc::inval, where + " '" + l.keypoints.back() + "': no attachment term");
    mvfit::Attachment a;
    for (uint32_t t = 0; t < d.term_counts[k]; ++t, ++next) {
      const mvfit_attach_term& c = d.terms[next];
      mvfit::AttachTerm at;
      at.joint = c.joint;
      at.coef = c.coef;
      if (c.landmark) at.landmark = c.landmark;
      if (offsets) {
        const mvfit_attach_offset& o = offsets[next];
        at.frame = o.frame_joint;
        for (int i = 0; i < 3; ++i) at.offset[static_cast<size_t>(i)] = o.offset[i];
      }
      // A landmark term says joint -1; anything else < 0 is an invalid joint index.
      if (c.joint < -1)
        fail(Errc::inval, where + " '" + l.keypoints.back() + "' term " + std::to_string(t) +
                              ": joint index " + std::to_string(c.joint) + " is negative");
      a.terms.push_back(std::move(at));
    }
    l.attachments.push_back(std::move(a));
  }
  for (uint32_t e = 0; e < d.num_edges; ++e) l.edges.push_back({d.edges[2 * e], d.edges[2 * e + 1]});
  return l;
}

}  // namespace

extern "C" {

int mvfit_layout_desc_init(mvfit_layout_desc* desc, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(desc);
    check_desc_version(version);
    // Field by field: a caller built against version 1 has a shorter struct.
    desc->version = version;
    desc->num_keypoints = 0;
    desc->name = nullptr;
    desc->keypoint_names = nullptr;
    desc->weights = nullptr;
    desc->term_counts = nullptr;
    desc->terms = nullptr;
    desc->num_edges = 0;
    desc->reserved_ = 0;
    desc->edges = nullptr;
    if (version >= 2) desc->term_offsets = nullptr;
  });
}

int mvfit_layout_builtin(mvfit_layout** out, const char* name) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(name);
    *out = mvfit::capi::make_layout_handle(mvfit::builtin_layout(name));
  });
}

const char* mvfit_layout_builtin_name(uint32_t i) {
  const auto& names = mvfit::builtin_layout_names();
  return i < names.size() ? names[i].c_str() : nullptr;
}

int mvfit_layout_new_custom(mvfit_layout** out, const mvfit_layout_desc* desc) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(desc);
    *out = mvfit::capi::make_layout_handle(from_desc(*desc));
  });
}

void mvfit_layout_free(mvfit_layout* layout) { delete layout; }

const char* mvfit_layout_name(const mvfit_layout* layout) {
  return layout ? layout->layout.name.c_str() : nullptr;
}

int mvfit_layout_num_keypoints(uint32_t* out, const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<uint32_t>(mvfit::capi::layout_of(layout).size());
  });
}

int mvfit_layout_keypoint_name(const char** out, const mvfit_layout* layout, uint32_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = checked(layout, index).keypoints[index].c_str();
  });
}

int mvfit_layout_find_keypoint(uint32_t* out, const mvfit_layout* layout, const char* name) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(name);
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    const int i = l.find(name);
    if (i < 0)
      mvfit::fail(mvfit::Errc::notfound, "layout '" + l.name + "' has no keypoint '" + name + "'");
    *out = static_cast<uint32_t>(i);
  });
}

int mvfit_layout_weight(double* out, const mvfit_layout* layout, uint32_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = checked(layout, index).weights[index];
  });
}

int mvfit_layout_num_edges(uint32_t* out, const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<uint32_t>(mvfit::capi::layout_of(layout).edges.size());
  });
}

int mvfit_layout_edges(int32_t* out, uint32_t capacity, uint32_t* out_count,
                       const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    const uint32_t n = static_cast<uint32_t>(l.edges.size());
    if (out_count) *out_count = n;
    if (capacity < n)
      mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < " +
                                            std::to_string(n) + " edges");
    if (n > 0) MVFIT_CHECK_NOT_NULL(out);
    for (uint32_t e = 0; e < n; ++e) {
      out[2 * e] = l.edges[e].parent;
      out[2 * e + 1] = l.edges[e].child;
    }
  });
}

int mvfit_layout_attachment(mvfit_attach_term* out, uint32_t capacity, uint32_t* out_count,
                            const mvfit_layout* layout, uint32_t index) {
  return mvfit::capi::guard(__func__, [&] {
    checked(layout, index);
    const auto& terms = layout->c_terms[index];
    const uint32_t n = static_cast<uint32_t>(terms.size());
    if (out_count) *out_count = n;
    if (capacity < n)
      mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < " +
                                            std::to_string(n) + " terms");
    MVFIT_CHECK_NOT_NULL(out);
    for (uint32_t t = 0; t < n; ++t) out[t] = terms[t];
  });
}

int mvfit_layout_attachment_offsets(mvfit_attach_offset* out, size_t capacity, size_t* out_count,
                                    const mvfit_layout* layout, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    if (index >= static_cast<size_t>(l.size()))
      mvfit::fail(mvfit::Errc::inval, "keypoint index " + std::to_string(index) + " out of range (layout '" +
                                          l.name + "' has " + std::to_string(l.size()) + " keypoints)");
    const auto& terms = l.attachments[index].terms;
    const size_t n = terms.size();
    if (!out && capacity == 0) {
      MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
      *out_count = n;
      return;
    }
    if (out_count) *out_count = n;
    if (capacity < n)
      mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(n) + " terms");
    MVFIT_CHECK_NOT_NULL(out);
    for (size_t t = 0; t < n; ++t) {
      out[t].frame_joint = terms[t].frame;
      out[t].reserved_ = 0;
      for (int i = 0; i < 3; ++i) out[t].offset[i] = terms[t].offset[static_cast<size_t>(i)];
    }
  });
}

int mvfit_layout_parts(int32_t* out, size_t capacity, size_t* out_count, const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    const size_t n = static_cast<size_t>(l.size());
    if (!out && capacity == 0) {
      MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
      *out_count = n;
      return;
    }
    if (out_count) *out_count = n;
    if (capacity < n)
      mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(n) + " keypoints");
    MVFIT_CHECK_NOT_NULL(out);
    for (size_t k = 0; k < n; ++k) out[k] = static_cast<int32_t>(l.part(static_cast<int>(k)));
  });
}

}  // extern "C"
