# Turns a text file into a C++ source defining `const char* const NAME` (NUL-terminated bytes)
# and `const size_t SIZE_NAME` in NAMESPACE, so a page can be served from the binary itself.
#   cmake -DINPUT=page.html -DOUTPUT=page.cc -DNAMESPACE=xfeat::view -DNAME=kViewPage
#         -DSIZE_NAME=kViewPageSize -DHEADER=platform/view/view_page.h -P embed_text.cmake
# Bytes are written as hex, so no character of the input can end a literal early.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
# About 16 bytes a line.
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n    " bytes "${bytes}")
get_filename_component(input_name "${INPUT}" NAME)
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${input_name} by cmake/embed_text.cmake. Do not edit.\n"
  "#include \"${HEADER}\"\n\n"
  "namespace ${NAMESPACE} {\n\n"
  "namespace {\nconst unsigned char bytes[] = {\n    ${bytes}0x00};\n}  // namespace\n\n"
  "const char* const ${NAME} = reinterpret_cast<const char*>(bytes);\n"
  "const size_t ${SIZE_NAME} = ${size};\n\n"
  "}  // namespace ${NAMESPACE}\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
