// An OpenGL 3.3 core context for drawing without a window on screen (the CLI's `--gl`, the GL
// tests): a hidden GLFW window whose context stays current on the creating thread. The lab draws
// through its own window's context instead.
#pragma once

struct GLFWwindow;

namespace stone::gl {

class OffscreenContext {
  public:
    // Throws stone::Error naming the problem when there is no display (DISPLAY unset, no X
    // server) or no OpenGL 3.3 core context to be had.
    OffscreenContext();
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

  private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace stone::gl
