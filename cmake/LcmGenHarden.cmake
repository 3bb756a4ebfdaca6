# Hardens the C++ headers lcm-gen 1.3.1 writes (run with cmake -P after lcm-gen -x;
# -DGEN_CPP_DIR=<dir holding cov/*.hpp>).
#
# The generated string decode is
#     int32_t __s_len__;  ...decode it...
#     if(__s_len__ > maxlen - pos) return -1;
#     this->s.assign(((const char*)buf) + offset + pos, __s_len__ - 1);
#     pos += __s_len__;
# and never refuses a length below 1 (a wire string's length counts its NUL, so
# a valid one is >= 1). With the length INT32_MIN, `__s_len__ - 1` is signed
# overflow; in practice it wraps to INT32_MAX and assign() reads 2 GiB past the
# buffer: one malformed message on the bus would crash a daemon (found by
# test/fuzz, regress/lcm_handlers/status-string-length-int-min.bin). Other
# negative lengths throw std::length_error (caught by cov::decode_lcm) after
# moving `pos` backwards. This script adds `__s_len__ < 1 ||` to every such
# guard and fails the build if a header has a string assign it did not guard,
# so a different lcm-gen cannot silently bring the hole back.
if(NOT GEN_CPP_DIR)
  message(FATAL_ERROR "LcmGenHarden.cmake: set -DGEN_CPP_DIR")
endif()
file(GLOB headers ${GEN_CPP_DIR}/cov/*.hpp)
foreach(h ${headers})
  file(READ ${h} text)
  string(REGEX MATCHALL "\\.assign\\(\\(\\(const char\\*\\)buf\\)" assigns "${text}")
  list(LENGTH assigns n_assign)
  string(REGEX REPLACE "if\\((__[A-Za-z0-9_]+_len__) > maxlen - pos\\) return -1;"
         "if(\\1 < 1 || \\1 > maxlen - pos) return -1; /* libcov: LcmGenHarden */"
         patched "${text}")
  string(REGEX MATCHALL "/\\* libcov: LcmGenHarden \\*/" guards "${patched}")
  list(LENGTH guards n_guard)
  if(NOT n_assign EQUAL n_guard)
    message(FATAL_ERROR "LcmGenHarden.cmake: ${h}: ${n_assign} string decodes but "
                        "${n_guard} guarded; lcm-gen's output changed, update this script")
  endif()
  if(NOT patched STREQUAL text)
    file(WRITE ${h} "${patched}")
  endif()
endforeach()
