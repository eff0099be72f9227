#pragma once
// The shipped default model (models/free_flyer_ur3_x118.xml), embedded in the
// binary at build time so that programs run without the source tree.

#include <string>

namespace proofline::models {

/// The MJCF text of the default model, byte for byte as shipped in models/.
const std::string& default_model_xml();

/// The default model's file name ("free_flyer_ur3_x118.xml"): the name under which
/// loaders put the text in MuJoCo's virtual file system and name it in messages.
const std::string& default_model_name();

}  // namespace proofline::models
