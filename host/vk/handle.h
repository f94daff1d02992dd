#pragma once
// One owned Vulkan handle, so that every RAII wrapper holds its handles in these and defaults its
// moves: the wrapper's members then say in their declaration order what is destroyed last.
#include <utility>

#include <volk.h>

namespace facemote::vk {

// `Handle` made from `Parent` (a VkDevice, or the VkInstance for instance-level objects), destroyed
// with `destroy` (vkDestroyBuffer, vkFreeMemory, ...) when the owner goes or is assigned over.
// Move-only; a moved-from Owned is empty. `destroy` is a pointer read when the Owned is made,
// because volk fills the Vulkan entry points at run time.
template <class Handle, class Parent = VkDevice>
class Owned {
 public:
  using Destroy = void(VKAPI_PTR*)(Parent, Handle, const VkAllocationCallbacks*);

  Owned() = default;
  // Empty until a vkCreate* call writes the handle through out().
  Owned(Parent parent, Destroy destroy) : parent_(parent), destroy_(destroy) {}
  ~Owned() { reset(); }
  Owned(Owned&& other) noexcept
      : parent_(other.parent_),
        destroy_(other.destroy_),
        handle_(std::exchange(other.handle_, Handle{})) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      parent_ = other.parent_;
      destroy_ = other.destroy_;
      handle_ = std::exchange(other.handle_, Handle{});
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;

  Handle get() const { return handle_; }
  // Where a vkCreate* or vkAllocate* call writes the new handle; the Owned must be empty.
  Handle* out() { return &handle_; }
  // Destroys the handle now (a no-op when empty).
  void reset() noexcept {
    if (handle_ != Handle{}) {
      destroy_(parent_, handle_, nullptr);
      handle_ = Handle{};
    }
  }

 private:
  Parent parent_{};
  Destroy destroy_ = nullptr;
  Handle handle_{};
};

}  // namespace facemote::vk
