// The reading and writing of [system] and [[contact]] (several masses), for scene.cpp.
#pragma once

#include <string>
#include <toml++/toml.h>

#include "stickslip/scene.hpp"

namespace stickslip::scene_detail {

// Whether the document has several masses ([system] or [[contact]]).
bool has_several(const toml::table& doc);
// Reads them (with name and [initial]) into scene.several; throws InputError "scene FILE:LINE: ...".
void read_several(const toml::table& doc, const std::string& path, Scene& scene);
// Inserts [system], [[contact]] and [initial] for scene.several.
void insert_several(toml::table& doc, const SystemScene& s);

}  // namespace stickslip::scene_detail
