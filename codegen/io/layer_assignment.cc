#include "codegen/io/layer_assignment.h"

#include <algorithm>
#include <map>

#include "codegen/codegen_error.h"

namespace xfeat::codegen {
namespace {

// Messages list at most this many layers or nodes: a foreign graph would otherwise fill pages.
constexpr size_t kMaxListed = 6;

std::string join_limited(const std::vector<std::string>& items) {
  std::string text;
  for (size_t i = 0; i < items.size() && i < kMaxListed; ++i) text += (i ? ", " : "") + items[i];
  if (items.size() > kMaxListed)
    text += " and " + std::to_string(items.size() - kMaxListed) + " more";
  return text;
}

std::string count_phrase(const std::vector<ExpectedLayer>& expected,
                         const std::vector<LayerCandidate>& candidates,
                         const AssignmentContext& context) {
  return context.label + ": ONNX graph has " + std::to_string(candidates.size()) + " " +
         context.nodes + ", " + context.model + " needs " + std::to_string(expected.size());
}

bool matches(const ExpectedLayer& layer, const LayerCandidate& candidate) {
  return layer.signature == candidate.signature &&
         (candidate.named_layer.empty() || candidate.named_layer == layer.name);
}

std::vector<size_t> assign_by_name(const std::vector<ExpectedLayer>& expected,
                                   const std::vector<LayerCandidate>& candidates,
                                   const AssignmentContext& context) {
  std::map<std::string, size_t> by_name;
  for (size_t c = 0; c < candidates.size(); ++c) {
    auto [it, fresh] = by_name.emplace(candidates[c].named_layer, c);
    if (!fresh) {
      throw CodegenError(context.label + ": " + candidates[it->second].description + " and " +
                         candidates[c].description + " both carry the weights of " +
                         candidates[c].named_layer);
    }
  }
  std::vector<size_t> assignment;
  std::vector<std::string> missing;
  for (const ExpectedLayer& layer : expected) {
    auto it = by_name.find(layer.name);
    if (it == by_name.end()) {
      missing.push_back(layer.name + " " + layer.signature);
      continue;
    }
    const LayerCandidate& candidate = candidates[it->second];
    if (candidate.signature != layer.signature) {
      throw CodegenError(context.label + ": " + candidate.description + " ('" + candidate.named_by +
                         "') is " + context.model + "'s " + layer.name + ", which must be " +
                         layer.signature + ", but it is " + candidate.signature);
    }
    assignment.push_back(it->second);
  }
  if (!missing.empty()) {
    throw CodegenError(count_phrase(expected, candidates, context) + ": missing " +
                       join_limited(missing));
  }
  return assignment;
}

// Position by position when the counts agree, so the message names the exact misfit.
std::vector<size_t> assign_by_position(const std::vector<ExpectedLayer>& expected,
                                       const std::vector<LayerCandidate>& candidates,
                                       const AssignmentContext& context) {
  std::vector<size_t> assignment;
  for (size_t i = 0; i < expected.size(); ++i) {
    const ExpectedLayer& layer = expected[i];
    const LayerCandidate& candidate = candidates[i];
    if (candidate.signature != layer.signature) {
      throw CodegenError(context.label + ": " + candidate.description + " (" + context.nodes +
                         " position " + std::to_string(i) + ") should be " + context.model + "'s " +
                         layer.name + " " + layer.signature + " but is " + candidate.signature);
    }
    if (!candidate.named_layer.empty() && candidate.named_layer != layer.name) {
      throw CodegenError(context.label + ": '" + candidate.named_by + "' of " +
                         candidate.description + " names " + candidate.named_layer +
                         ", but the node sits where " + context.model + " has " + layer.name);
    }
    assignment.push_back(i);
  }
  return assignment;
}

// Counts differ: align in order (longest common subsequence) to say what is missing or extra.
[[noreturn]] void explain_count_mismatch(const std::vector<ExpectedLayer>& expected,
                                         const std::vector<LayerCandidate>& candidates,
                                         const AssignmentContext& context) {
  const size_t n = expected.size();
  const size_t m = candidates.size();
  std::vector<std::vector<size_t>> best(n + 1, std::vector<size_t>(m + 1, 0));
  for (size_t i = n; i-- > 0;) {
    for (size_t j = m; j-- > 0;) {
      best[i][j] = matches(expected[i], candidates[j]) ? best[i + 1][j + 1] + 1
                                                       : std::max(best[i + 1][j], best[i][j + 1]);
    }
  }
  std::vector<std::string> missing;
  std::vector<std::string> extra;
  size_t i = 0;
  size_t j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && matches(expected[i], candidates[j]) &&
        best[i][j] == best[i + 1][j + 1] + 1) {
      ++i;
      ++j;
    } else if (i < n && (j == m || best[i + 1][j] >= best[i][j + 1])) {
      missing.push_back(expected[i].name + " " + expected[i].signature);
      ++i;
    } else {
      extra.push_back(candidates[j].description + " " + candidates[j].signature);
      ++j;
    }
  }
  std::string message = count_phrase(expected, candidates, context);
  if (!missing.empty()) message += ": missing " + join_limited(missing);
  if (!extra.empty())
    message += (missing.empty() ? ": " : "; ") + std::string("unexpected ") + join_limited(extra);
  throw CodegenError(message);
}

}  // namespace

std::vector<size_t> assign_layers(const std::vector<ExpectedLayer>& expected,
                                  const std::vector<LayerCandidate>& candidates,
                                  const AssignmentContext& context) {
  const bool all_named = !candidates.empty() && std::all_of(candidates.begin(), candidates.end(),
                                                            [](const LayerCandidate& c) {
                                                              return !c.named_layer.empty();
                                                            });
  if (all_named) return assign_by_name(expected, candidates, context);
  if (candidates.size() == expected.size()) {
    return assign_by_position(expected, candidates, context);
  }
  explain_count_mismatch(expected, candidates, context);
}

}  // namespace xfeat::codegen
