#include "cbfnav/core/filters/passthrough_filter.h"

namespace cbfnav::core {

void PassthroughFilter::DoFilter(const FilterRequest& request, FilterResult* result) {
  result->u = request.u_nom.cwiseMax(request.u_lo).cwiseMin(request.u_hi);
  result->status = FilterStatus::kUnfiltered;
}

}  // namespace cbfnav::core
