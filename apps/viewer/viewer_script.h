#pragma once
// `chiaro view --script FILE`: a JSON list of input events replayed one per frame (or
// after waits), through the same handlers as the window's own input, so the viewer can be
// tested and demonstrated without a person. Each event is an object with one key:
//   {"wait": N}                         N frames
//   {"key": "H"}                        a key press (see the key bindings in viewer.h)
//   {"drag": {"from": [x, y], "to": [x, y], "button": "left"|"middle"|"right",
//             "frames": 10}}            mouse motion with a button held, window pixels
//   {"scroll": clicks}                  the wheel (dolly)
//   {"set": {"name": NAME, "value": V}} a control of the panels: "ao" (none or a method),
//                                       "op", "exposure" ("auto" or an EV100), "bloom",
//                                       "adaptation" (booleans), "inspect" (a resource or
//                                       "none"), "inspect-mode" ("pip"|"full"), "ui" (bool),
//                                       or a tunable by name ("bloom strength" ...)
//   {"resize": [w, h]}                  the window's size
//   {"open": PATH} / {"drop": PATH}     load a scene (the menu's Open / a dropped file)
//   {"reload-shaders": true}            hot reload from the shader folder
//   {"screenshot": PATH, "ui": false}   PNG of the frame (with the panels when "ui" is true)
//   {"hdr": PATH}                       EXR of the HDR frame, cd/m²
//   {"ground-truth": {"samples": N}}    ray-trace the view's AO and wait for it
//   {"record": PATH} / {"stop": true}   record the camera path / stop and write it
//   {"play": PATH}                      play a camera path (render --camera-path's format)
//   {"stats": PATH}                     write the viewer's state as JSON (for tests)
//   {"wait-file": PATH}                 wait (drawing frames) until PATH exists: a test's cue
//   {"quit": true}
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace chiaro::viewer {

struct ScriptEvent {
    std::string type;    ///< the key above
    nlohmann::json args; ///< its value
};

/// Reads and checks a script; throws IoError naming the file and the event's index.
std::vector<ScriptEvent> loadScript(const std::filesystem::path& path);

} // namespace chiaro::viewer
