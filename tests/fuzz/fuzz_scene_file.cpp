// libFuzzer target: the scene-file parser on arbitrary bytes.
//
// Bytes that are not JSON are rejected by nlohmann-json (read_scene_file turns
// that into a scene_error); any JSON document must then either parse into a
// scene or be rejected by parse_scene with crushprob::invalid_parameter (of
// which io::scene_error is one). Any other exception escapes and aborts, which
// libFuzzer and the replay driver report as a crash.

#include <crushprob/io/scene_file.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {
        return 0;  // not JSON (or a number beyond double): read_scene_file's "not valid JSON"
    }
    try {
        const auto scene = crushprob::io::parse_scene(json);
        (void)scene;
    } catch (const crushprob::invalid_parameter&) {
        // scene_error and model constructors' rejections: the documented outcomes.
    }
    return 0;
}
