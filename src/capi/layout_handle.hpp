// The opaque mvfit_layout handle: the core Layout, plus the attachment terms in
// C form so queries can hand out pointers that live as long as the handle. Other
// shim files (the fitter) include this to reach the core Layout.
#pragma once

#include <vector>

#include "core/common/error.hpp"
#include "core/layout/layout.hpp"
#include "mvfit/layout.h"

struct mvfit_layout {
  mvfit::Layout layout;
  std::vector<std::vector<mvfit_attach_term>> c_terms;  // per keypoint, views into layout
};

namespace mvfit::capi {

// A new handle owning a copy of a validated layout.
mvfit_layout* make_layout_handle(Layout layout);

// The core layout of a handle; Errc::inval if NULL.
inline const Layout& layout_of(const mvfit_layout* h, const char* what = "layout") {
  if (!h) fail(Errc::inval, std::string(what) + " must not be NULL");
  return h->layout;
}

}  // namespace mvfit::capi
