// A screen for .vtu files before they reach VTK's XML reader (docs/reliability.md). VTK 9.1
// trusts the file: an unknown or missing DataArray type makes vtkXMLReader dereference a null
// array (SIGSEGV), and declared sizes (NumberOfPoints, appended-data block headers) are allocated
// before any data is read (std::bad_alloc, or an out-of-memory abort under ASan); a block size
// of 0 makes vtkXMLDataParser::ReadCompressedData divide by zero (SIGFPE). All of them were
// found by fuzz/vtu_fuzzer.cpp. The screen refuses such files with an InputError naming them;
// it accepts everything densa's writers (io/vtu_*.cpp) and ParaView write.
#pragma once

#include <string>
#include <string_view>

namespace densa::io {

// Throws densa::InputError (naming `source`) if the VTK XML text `file` has an array without a
// type or of a type VTK does not know, a count above 2^28, or an appended-data header whose sizes
// exceed what the file holds (compressed blocks and raw arrays) or 1 GiB (an uncompressed block),
// blocks of 0 bytes, or a zlib/LZ4 block declared larger than its compressed bytes can inflate to.
// Appended headers are checked for encoding="raw" (what densa and ParaView write); base64-encoded
// appended or inline data is left to VTK.
void screen_vtu(std::string_view file, const std::string& source);

}  // namespace densa::io
