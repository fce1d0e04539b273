#include "tests/fuzz/seeds/seed_corpus.h"

#include "tests/fuzz/seeds/http_request_seeds.h"
#include "tests/fuzz/seeds/onnx_model_builder.h"
#include "tests/fuzz/seeds/pickle_writer.h"
#include "tests/fuzz/seeds/tiny_checkpoint.h"
#include "tests/fuzz/seeds/untrusted_input_seeds.h"
#include "tests/fuzz/seeds/zip_writer.h"

namespace xfeat::fuzz {
namespace {

Seed serialized(const std::string& name, const onnx::ModelProto& model) {
  const std::string bytes = model.SerializeAsString();
  return {name, std::vector<uint8_t>(bytes.begin(), bytes.end())};
}

// A protocol-4 state dict as newer torch writes it: FRAME, SHORT_BINUNICODE, STACK_GLOBAL,
// MEMOIZE, and BUILD of {'_metadata': {}} on the OrderedDict.
std::vector<uint8_t> protocol4_state_dict() {
  PickleWriter p;
  p.proto(4).op(0x95).raw({0, 0, 0, 0, 0, 0, 0, 0});
  p.short_unicode("collections").short_unicode("OrderedDict").op(0x93).op(0x94);
  p.empty_tuple().reduce().op(0x94);
  p.short_unicode("w").torch_tensor("FloatStorage", "0", 2, 0, {2}, {1}).setitem();
  p.empty_dict().short_unicode("_metadata").empty_dict().setitem().build().stop();
  return p.bytes();
}

// Every other opcode family the reader accepts, nested, with the memo in use.
std::vector<uint8_t> all_opcode_families() {
  PickleWriter p;
  p.proto(2).mark().none().boolean(true).integer(-5).integer(70000).integer(int64_t{1} << 40);
  p.binfloat(0.25).short_unicode("s").binput(1).binget(1);
  p.empty_list().mark().integer(1).integer(2).appends().integer(3).append();
  p.empty_dict().unicode("k").empty_tuple().op(0x85).setitem();
  p.op(0x86).op(0x87).tuple().stop();
  return p.bytes();
}

}  // namespace

std::vector<Corpus> seed_corpora() {
  const std::vector<uint8_t> p4 = protocol4_state_dict();
  Corpus checkpoint{"checkpoint_reader", {}};
  checkpoint.seeds.push_back({"tiny_checkpoint.pt", tiny_checkpoint().zip});
  checkpoint.seeds.push_back({"tiny_checkpoint_archive.pt", tiny_checkpoint("archive").zip});
  checkpoint.seeds.push_back(
      {"protocol4_checkpoint.pt",
       write_zip({{"p4/data.pkl", p4}, {"p4/data/0", {0, 0, 128, 63, 0, 0, 0, 64}}})});

  Corpus onnx{"onnx_reader", {}};
  onnx.seeds.push_back(serialized("single_conv.onnx", single_conv_model(false)));
  onnx.seeds.push_back(serialized("single_conv_bn.onnx", single_conv_model(true)));
  onnx.seeds.push_back(serialized("single_gemm.onnx", single_gemm_model()));
  // Dims only: the full layer mapping runs, then reading the (absent) data fails.
  onnx.seeds.push_back(serialized("backbone_folded_dims.onnx", xfeat_backbone_model(nullptr, {})));
  onnx.seeds.push_back(
      serialized("backbone_kept_named_dims.onnx",
                 xfeat_backbone_model(nullptr, {BatchNormForm::kKept, /*canonical_names=*/true})));
  onnx.seeds.push_back(serialized("fine_matcher_matmul_dims.onnx",
                                  xfeat_fine_matcher_model(nullptr, LinearForm::kMatMulAdd)));

  Corpus pickle{"pickle_reader", {}};
  PickleWriter tiny_state_dict;
  tiny_state_dict.proto(2).empty_dict().mark();
  tiny_state_dict.unicode("a").torch_tensor("FloatStorage", "0", 4, 0, {2, 2}, {2, 1});
  tiny_state_dict.unicode("b").torch_tensor("LongStorage", "1", 1, 0, {}, {});
  tiny_state_dict.setitems().stop();
  pickle.seeds.push_back({"state_dict_protocol2.pkl", tiny_state_dict.bytes()});
  pickle.seeds.push_back({"state_dict_protocol4.pkl", p4});
  pickle.seeds.push_back({"all_opcode_families.pkl", all_opcode_families()});

  std::vector<Corpus> corpora = {checkpoint, onnx, pickle};
  for (Corpus& c : untrusted_input_corpora()) corpora.push_back(std::move(c));
  corpora.push_back(http_request_corpus());
  return corpora;
}

}  // namespace xfeat::fuzz
