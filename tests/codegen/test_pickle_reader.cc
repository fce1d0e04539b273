// The restricted unpickler on hand-written streams: each opcode family, the memo, nesting, and
// every refusal (forbidden globals, unsupported opcodes, truncation, stack misuse).
#include "codegen/io/pickle_reader.h"

#include <gtest/gtest.h>

#include <string>

#include "codegen/codegen_error.h"
#include "tests/fuzz/seeds/seed_corpus.h"

namespace xfeat::codegen {
namespace {

// Streams are written as "..."s literals: operands contain NUL bytes that a plain literal would
// end at. Mind hex escapes: "\x00" "abc" is split because \x00abc would be one escape.
using namespace std::string_literals;

PickleDocument parse(const std::string& stream) {
  return read_pickle(reinterpret_cast<const uint8_t*>(stream.data()), stream.size(), "test.pkl");
}

// The CodegenError text read_pickle throws for `stream` ("" if it does not throw).
std::string error_of(const std::string& stream) {
  try {
    parse(stream);
  } catch (const CodegenError& e) {
    return e.what();
  }
  return "";
}

TEST(PickleReader, Scalars) {
  const PickleDocument doc = parse(
      "\x80\x02("                       // PROTO 2, MARK
      "N\x88\x89"                       // NONE NEWTRUE NEWFALSE
      "K\x05" "M\x34\x12"               // BININT1 5, BININT2 0x1234
      "J\xf9\xff\xff\xff"               // BININT -7
      "\x8a\x01\xff" "\x8a\x00"         // LONG1 -1, LONG1 0 (zero bytes)
      "\x8a\x05\x00\x00\x00\x00\x01"    // LONG1 2^32
      "G\x3f\xf8\x00\x00\x00\x00\x00\x00"  // BINFLOAT 1.5 (big-endian)
      "t."s);
  const PickleValue& t = doc.root();
  ASSERT_TRUE(t.is(PickleKind::kTuple));
  ASSERT_EQ(t.items.size(), 10u);
  EXPECT_TRUE(t.items[0]->is(PickleKind::kNone));
  EXPECT_TRUE(t.items[1]->is(PickleKind::kBool) && t.items[1]->boolean);
  EXPECT_TRUE(t.items[2]->is(PickleKind::kBool) && !t.items[2]->boolean);
  EXPECT_EQ(t.items[3]->integer, 5);
  EXPECT_EQ(t.items[4]->integer, 0x1234);
  EXPECT_EQ(t.items[5]->integer, -7);
  EXPECT_EQ(t.items[6]->integer, -1);
  EXPECT_EQ(t.items[7]->integer, 0);
  EXPECT_EQ(t.items[8]->integer, int64_t{1} << 32);
  EXPECT_TRUE(t.items[9]->is(PickleKind::kFloat));
  EXPECT_EQ(t.items[9]->real, 1.5);
}

TEST(PickleReader, StringsAndBytes) {
  const PickleDocument doc = parse(
      "\x80\x04("                                // PROTO 4, MARK
      "X\x03\x00\x00\x00" "abc"                   // BINUNICODE
      "\x8c\x02hi"                                // SHORT_BINUNICODE
      "\x8d\x01\x00\x00\x00\x00\x00\x00\x00z"      // BINUNICODE8
      "U\x02py"                                    // SHORT_BINSTRING
      "T\x01\x00\x00\x00q"                          // BINSTRING
      "C\x02\x00\x01"                              // SHORT_BINBYTES
      "B\x01\x00\x00\x00\xff"                      // BINBYTES
      "X\x00\x00\x00\x00"                          // BINUNICODE ''
      "t."s);
  const PickleValue& t = doc.root();
  ASSERT_EQ(t.items.size(), 8u);
  EXPECT_EQ(t.items[0]->text, "abc");
  EXPECT_EQ(t.items[1]->text, "hi");
  EXPECT_EQ(t.items[2]->text, "z");
  EXPECT_EQ(t.items[3]->text, "py");
  EXPECT_EQ(t.items[4]->text, "q");
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(t.items[i]->is(PickleKind::kString)) << i;
  EXPECT_TRUE(t.items[5]->is(PickleKind::kBytes));
  EXPECT_EQ(t.items[5]->text, "\x00\x01"s);
  EXPECT_TRUE(t.items[6]->is(PickleKind::kBytes));
  EXPECT_EQ(t.items[7]->text, "");
}

TEST(PickleReader, NestedTuplesListsAndDicts) {
  const PickleDocument doc = parse(
      "\x80\x02}("                           // EMPTY_DICT, MARK
      "K\x01" "K\x02\x85"                    // 1: (2,)
      "K\x03" "K\x04K\x05\x86"               // 3: (4, 5)
      "K\x06" "K\x07K\x08K\x09\x87"          // 6: (7, 8, 9)
      "K\x0a" "(K\x0b(K\x0c)t\x85t"          // 10: (11, ((12, ()),)) nested MARK tuples
      "u"                                    // SETITEMS
      // 'l': [1, 2, 3, 4, 5] via APPEND and APPENDS
      "X\x01\x00\x00\x00l]K\x01" "aK\x02" "aK\x03" "a(K\x04K\x05" "es"
      "."s);
  const PickleValue& d = doc.root();
  ASSERT_TRUE(d.is(PickleKind::kDict));
  ASSERT_EQ(d.entries.size(), 5u);
  EXPECT_EQ(d.entries[0].second->items.size(), 1u);
  EXPECT_EQ(d.entries[1].second->items[1]->integer, 5);
  EXPECT_EQ(d.entries[2].second->items[2]->integer, 9);
  const PickleValue* deep = d.entries[3].second;
  ASSERT_EQ(deep->items.size(), 2u);
  EXPECT_EQ(deep->items[0]->integer, 11);
  const PickleValue* inner = deep->items[1]->items[0];
  ASSERT_TRUE(inner->is(PickleKind::kTuple));
  EXPECT_EQ(inner->items[0]->integer, 12);
  EXPECT_TRUE(inner->items[1]->is(PickleKind::kTuple));
  EXPECT_TRUE(inner->items[1]->items.empty());
  EXPECT_EQ(d.entries[4].first->text, "l");
  const PickleValue* list = d.entries[4].second;
  ASSERT_TRUE(list->is(PickleKind::kList));
  ASSERT_EQ(list->items.size(), 5u);
  EXPECT_EQ(list->items[4]->integer, 5);
}

TEST(PickleReader, MemoSharesValues) {
  const PickleDocument doc = parse(
      "\x80\x02(X\x01\x00\x00\x00sq\x07"          // MARK 's' BINPUT 7
      "h\x07"                                      // BINGET 7
      "K\x09r\x00\x01\x00\x00j\x00\x01\x00\x00"  // 9 LONG_BINPUT 256 LONG_BINGET 256
      "t."s);
  const PickleValue& t = doc.root();
  ASSERT_EQ(t.items.size(), 4u);
  EXPECT_EQ(t.items[0], t.items[1]);  // the same value, not a copy
  EXPECT_EQ(t.items[0]->text, "s");
  EXPECT_EQ(t.items[2], t.items[3]);
  EXPECT_EQ(t.items[2]->integer, 9);
}

TEST(PickleReader, MemoizeNumbersFromMemoSize) {
  const PickleDocument doc = parse("\x80\x04K\x01\x94K\x02\x94h\x00\x87."s);
  const PickleValue& t = doc.root();
  ASSERT_EQ(t.items.size(), 3u);
  EXPECT_EQ(t.items[0]->integer, 1);
  EXPECT_EQ(t.items[1]->integer, 2);
  EXPECT_EQ(t.items[2]->integer, 1);
}

TEST(PickleReader, MissingMemoKeyIsNamed) {
  EXPECT_NE(error_of("\x80\x02h\x09."s).find("memo key 9 was never stored"), std::string::npos);
}

TEST(PickleReader, AllowedGlobalsAndCalls) {
  const PickleDocument doc = parse(
      "\x80\x02(ccollections\nOrderedDict\n)R"                        // OrderedDict()
      "\x8c\x05torch\x8c\x0c" "FloatStorage\x93"                      // STACK_GLOBAL
      "ctorch._utils\n_rebuild_tensor_v2\n(K\x01t" "R"               // _rebuild_tensor_v2(1)
      "(X\x07\x00\x00\x00storageK\x00tQ"                              // BINPERSID
      "t."s);
  const PickleValue& t = doc.root();
  ASSERT_EQ(t.items.size(), 4u);
  EXPECT_TRUE(t.items[0]->is(PickleKind::kDict));
  EXPECT_TRUE(t.items[1]->is(PickleKind::kGlobal));
  EXPECT_EQ(t.items[1]->text, "torch FloatStorage");
  ASSERT_TRUE(t.items[2]->is(PickleKind::kCall));
  EXPECT_EQ(t.items[2]->text, "torch._utils _rebuild_tensor_v2");
  EXPECT_EQ(t.items[2]->items[0]->items[0]->integer, 1);
  ASSERT_TRUE(t.items[3]->is(PickleKind::kPersistentId));
  EXPECT_EQ(t.items[3]->items[0]->items[0]->text, "storage");
}

TEST(PickleReader, BuildStateOnOrderedDictIsIgnored) {
  // What torch.save writes for a state dict carrying _metadata.
  const PickleDocument doc = parse(
      "\x80\x02\x63" "collections\nOrderedDict\n)R"
      "X\x01\x00\x00\x00" "aK\x01s"
      "}X\x09\x00\x00\x00_metadata}sb."s);
  ASSERT_TRUE(doc.root().is(PickleKind::kDict));
  ASSERT_EQ(doc.root().entries.size(), 1u);
  EXPECT_EQ(doc.root().entries[0].first->text, "a");
}

TEST(PickleReader, ForbiddenGlobalIsNamed) {
  const std::string error = error_of("cos\nsystem\n(X\x02\x00\x00\x00lstR."s);
  EXPECT_NE(error.find("forbidden global 'os system'"), std::string::npos) << error;
  EXPECT_NE(error.find("test.pkl"), std::string::npos) << error;

  EXPECT_NE(error_of("\x80\x04\x8c\x08" "builtins\x8c\x04" "eval\x93."s)
                .find("forbidden global 'builtins eval'"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02\x63torch._utils\n_rebuild_parameter\n."s)
                .find("forbidden global 'torch._utils _rebuild_parameter'"),
            std::string::npos);
}

TEST(PickleReader, UnsupportedOpcodeIsNamedWithOffset) {
  EXPECT_NE(error_of("\x80\x02(iSomething\n."s)
                .find("unsupported pickle opcode 'i' (INST) at offset 3"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02K\x01\x81."s).find("'\\x81' (NEWOBJ) at offset 4"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02\xff"s).find("(unknown)"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02K\x01" "0."s).find("(POP)"), std::string::npos);
}

TEST(PickleReader, RefusesMisuseOfAllowedGlobals) {
  EXPECT_NE(error_of("\x80\x02\x63torch\nFloatStorage\n)R."s).find("is not callable"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02\x63" "collections\nOrderedDict\nK\x01\x85R."s)
                .find("OrderedDict called with arguments"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02K\x01)R."s).find("REDUCE of a int"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02]}b."s).find("BUILD on a list"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02)K\x01K\x02s."s).find("SETITEM on a tuple"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02}K\x01" "a."s).find("APPEND on a dict"), std::string::npos);
}

TEST(PickleReader, RefusesTruncatedAndMalformedStreams) {
  EXPECT_NE(error_of(""s).find("without STOP"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02K\x01"s).find("without STOP"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02X\x64\x00\x00\x00" "abc."s).find("runs past the end"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02\x8d\xff\xff\xff\xff\xff\xff\xff\xff."s).find("runs past the end"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02J\x01\x00"s).find("truncated operand"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02T\xff\xff\xff\xff."s).find("negative length"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02\x8a\x09\x00\x00\x00\x00\x00\x00\x00\x00\x00."s).find("64 bits"),
            std::string::npos);
  EXPECT_NE(error_of("\x80\x02\x63os"s).find("unterminated name"), std::string::npos);
  EXPECT_NE(error_of("\x80\x09N."s).find("pickle protocol 9"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02t."s).find("no MARK open"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02."s).find("stack underflow"), std::string::npos);
  // Items below a MARK cannot be popped across it, as in CPython.
  EXPECT_NE(error_of("\x80\x02K\x01(\x85."s).find("stack underflow"), std::string::npos);
  EXPECT_NE(error_of("\x80\x02}(K\x01u."s).find("odd number"), std::string::npos);
}

TEST(PickleReader, SelfReferenceDoesNotLoopOrLeak) {
  // l = []; l.append(l): a cycle through the memo.
  const PickleDocument doc = parse("\x80\x02]q\x00h\x00" "a."s);
  const PickleValue& list = doc.root();
  ASSERT_TRUE(list.is(PickleKind::kList));
  ASSERT_EQ(list.items.size(), 1u);
  EXPECT_EQ(list.items[0], &list);
}

TEST(PickleReader, AllowList) {
  EXPECT_TRUE(is_allowed_pickle_global("collections OrderedDict"));
  EXPECT_TRUE(is_allowed_pickle_global("torch._utils _rebuild_tensor_v2"));
  for (const char* storage : {"Float", "Double", "Half", "Long", "Int", "Short", "Char", "Byte",
                              "Bool", "BFloat16"}) {
    EXPECT_TRUE(is_allowed_pickle_global(std::string("torch ") + storage + "Storage")) << storage;
  }
  EXPECT_FALSE(is_allowed_pickle_global("torch load"));
  EXPECT_FALSE(is_allowed_pickle_global("os system"));
  EXPECT_FALSE(is_allowed_pickle_global("collections OrderedDictX"));
}

// The fuzz seeds must stay valid, or the fuzzer starts from inputs the reader rejects up front.
TEST(PickleReader, FuzzSeedsAreValidStreams) {
  for (const fuzz::Corpus& corpus : fuzz::seed_corpora()) {
    if (corpus.reader != "pickle_reader") continue;
    for (const fuzz::Seed& seed : corpus.seeds) {
      EXPECT_NO_THROW(read_pickle(seed.bytes.data(), seed.bytes.size(), seed.name)) << seed.name;
    }
  }
}

}  // namespace
}  // namespace xfeat::codegen
