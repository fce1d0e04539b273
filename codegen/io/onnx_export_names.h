// Recognising canonical layer names inside exported tensor names. Exporters keep PyTorch names
// ("skip1.1.weight"), prefix them ("c.block1_0.weight"), or number them ("1268"): after turning
// "_<digit>" into ".<digit>", a name is taken to name a layer when "<layer><suffix>" ends it at a
// '.' boundary.
#pragma once

#include <string>
#include <vector>

namespace xfeat::codegen {

// The layer of `layers` that `tensor_name` names with one of `suffixes`, or "" if none.
std::string layer_named_by(const std::string& tensor_name, const std::vector<std::string>& layers,
                           const std::vector<std::string>& suffixes);

}  // namespace xfeat::codegen
