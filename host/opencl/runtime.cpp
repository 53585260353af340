// Device enumeration, per-device contexts and the program cache.
#include "opencl/runtime.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace fsw::opencl {

namespace {

std::string typeName(cl_device_type t) {
    if (t & CL_DEVICE_TYPE_GPU) return "GPU";
    if (t & CL_DEVICE_TYPE_CPU) return "CPU";
    if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    if (t & CL_DEVICE_TYPE_CUSTOM) return "custom";
    return "default";
}

// Drivers pad some strings with spaces or NULs.
std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\0' || std::isspace(static_cast<unsigned char>(s.back()))))
        s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    return s.substr(b);
}

template <cl_uint Name, typename Obj>
auto info(const Obj& obj, const char* call, const std::string& who) {
    cl_int st = CL_SUCCESS;
    auto v = obj.template getInfo<Name>(&st);
    checkCl(st, call, who);
    return v;
}

std::vector<DeviceEntry> enumerate() {
    std::vector<DeviceEntry> out;
    std::vector<cl::Platform> platforms;
    const cl_int st = cl::Platform::get(&platforms);
    // ocl-icd answers CL_PLATFORM_NOT_FOUND_KHR when it finds no vendor (e.g. with
    // OCL_ICD_VENDORS pointing nowhere); other loaders may answer success with none.
    if (st == CL_PLATFORM_NOT_FOUND_KHR || st == CL_DEVICE_NOT_FOUND) return out;
    checkCl(st, "clGetPlatformIDs", "");
    for (const cl::Platform& p : platforms) {
        const std::string pname =
            trimmed(info<CL_PLATFORM_NAME>(p, "clGetPlatformInfo(CL_PLATFORM_NAME)", ""));
        std::vector<cl::Device> devs;
        const cl_int ds = p.getDevices(CL_DEVICE_TYPE_ALL, &devs);
        if (ds == CL_DEVICE_NOT_FOUND) continue;
        checkCl(ds, "clGetDeviceIDs", "(platform '" + pname + "')");
        for (const cl::Device& d : devs) {
            DeviceEntry e;
            e.platform = p;
            e.device = d;
            DeviceInfo& di = e.info;
            di.index = int(out.size());
            di.platform = pname;
            di.name = trimmed(info<CL_DEVICE_NAME>(d, "clGetDeviceInfo(CL_DEVICE_NAME)", pname));
            const std::string& who = di.name;
            di.version = trimmed(info<CL_DEVICE_VERSION>(d, "clGetDeviceInfo", who));
            di.type = typeName(info<CL_DEVICE_TYPE>(d, "clGetDeviceInfo", who));
            di.computeUnits = int(info<CL_DEVICE_MAX_COMPUTE_UNITS>(d, "clGetDeviceInfo", who));
            di.globalMemBytes = info<CL_DEVICE_GLOBAL_MEM_SIZE>(d, "clGetDeviceInfo", who);
            const std::string ext = info<CL_DEVICE_EXTENSIONS>(d, "clGetDeviceInfo", who);
            di.fp64 = ext.find("cl_khr_fp64") != std::string::npos;
            out.push_back(std::move(e));
        }
    }
    return out;
}

bool isIdentifier(const std::string& s) {
    if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return true;
}

}  // namespace

const std::vector<DeviceEntry>& devices() {
    // Leaked on purpose: see deviceContext().
    static const std::vector<DeviceEntry>* list = new std::vector<DeviceEntry>(enumerate());
    return *list;
}

BuildOptions& BuildOptions::define(const std::string& name, const std::string& value) {
    defines[name] = value;
    return *this;
}

std::string BuildOptions::str() const {
    std::string s;
    for (const auto& [name, value] : defines) {
        if (!isIdentifier(name)) throw Error("OpenCL build option: bad macro name '" + name + "'");
        for (char c : value)
            if (std::isspace(static_cast<unsigned char>(c)))
                throw Error("OpenCL build option: value of " + name + " holds white space");
        if (!s.empty()) s += ' ';
        s += "-D " + name + (value.empty() ? "" : "=" + value);
    }
    if (!flags.empty()) s += (s.empty() ? "" : " ") + flags;
    return s;
}

uint64_t sourceHash(const std::string& text) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

DeviceContext::DeviceContext(const DeviceEntry& e) : info_(e.info), device_(e.device) {
    cl_int st = CL_SUCCESS;
    context_ = cl::Context(device_, nullptr, nullptr, nullptr, &st);
    check(st, "clCreateContext");
    queue_ = cl::CommandQueue(context_, device_, cl::QueueProperties::None, &st);
    check(st, "clCreateCommandQueue");
    cl_ulong maxAlloc = 0;
    check(device_.getInfo(CL_DEVICE_MAX_MEM_ALLOC_SIZE, &maxAlloc),
          "clGetDeviceInfo(CL_DEVICE_MAX_MEM_ALLOC_SIZE)");
    deviceMaxAlloc_ = info_.globalMemBytes ? std::min<uint64_t>(maxAlloc, info_.globalMemBytes)
                                           : uint64_t(maxAlloc);
}

uint64_t DeviceContext::maxAllocBytes() const {
    uint64_t limit = deviceMaxAlloc_;
    if (const char* e = std::getenv("FSW_OPENCL_MAX_ALLOC"); e && *e) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(e, &end, 10);
        if (*end != '\0' || v == 0)
            throw InputError(std::string("FSW_OPENCL_MAX_ALLOC='") + e +
                             "': expected a positive number of bytes");
        limit = std::min<uint64_t>(limit, v);
    }
    return limit;
}

void DeviceContext::check(cl_int status, const std::string& call) const {
    if (status != CL_SUCCESS) throw Error(clErrorMessage(call, status, info_.name));
}

cl::Program DeviceContext::program(const std::string& label, const std::string& source,
                                   const BuildOptions& options) {
    const std::string opts = options.str();
    const Key key{opts, sourceHash(source)};
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = programs_.find(key); it != programs_.end()) return it->second;
    cl_int st = CL_SUCCESS;
    cl::Program prog(context_, source, false, &st);
    check(st, "clCreateProgramWithSource(" + label + ")");
    st = prog.build(std::vector<cl::Device>{device_}, opts.c_str());
    ++builds_;
    if (st != CL_SUCCESS) {
        cl_int ls = CL_SUCCESS;
        std::string log = prog.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_, &ls);
        if (ls != CL_SUCCESS) log = "(no build log: " + clErrorName(ls) + ")";
        throw Error(clErrorMessage(
            "clBuildProgram", st, info_.name,
            "building " + label + " with options '" + opts + "'\nbuild log:\n" + trimmed(log)));
    }
    programs_.emplace(key, prog);
    return prog;
}

int DeviceContext::programBuilds() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return builds_;
}

cl::Kernel DeviceContext::kernel(const cl::Program& program, const std::string& name) {
    cl_int st = CL_SUCCESS;
    cl::Kernel k(program, name.c_str(), &st);
    check(st, "clCreateKernel(" + name + ")");
    return k;
}

cl::Buffer DeviceContext::buffer(std::size_t bytes, cl_mem_flags flags) {
    const uint64_t limit = maxAllocBytes();
    if (bytes > limit)
        throw InputError("OpenCL buffer of " + std::to_string(bytes) + " bytes on device " +
                         info_.name + ": over its largest allocation of " +
                         std::to_string(limit) + " bytes (CL_DEVICE_MAX_MEM_ALLOC_SIZE" +
                         (limit < deviceMaxAlloc_ ? ", lowered by FSW_OPENCL_MAX_ALLOC" : "") +
                         "); ask for a smaller image, zoom or step, or use the CPU backend");
    cl_int st = CL_SUCCESS;
    cl::Buffer b(context_, flags, bytes == 0 ? 4 : bytes, nullptr, &st);
    check(st, "clCreateBuffer(" + std::to_string(bytes) + " bytes)");
    return b;
}

void DeviceContext::write(const cl::Buffer& b, std::size_t bytes, const void* src,
                          std::size_t offset) {
    if (bytes == 0) return;
    check(queue_.enqueueWriteBuffer(b, CL_TRUE, offset, bytes, src), "clEnqueueWriteBuffer");
}

void DeviceContext::read(const cl::Buffer& b, std::size_t bytes, void* dst, std::size_t offset) {
    if (bytes == 0) return;
    check(queue_.enqueueReadBuffer(b, CL_TRUE, offset, bytes, dst), "clEnqueueReadBuffer");
}

void DeviceContext::fill(const cl::Buffer& b, std::size_t bytes, cl_uint value) {
    if (bytes == 0) return;
    check(queue_.enqueueFillBuffer(b, value, 0, bytes), "clEnqueueFillBuffer");
}

void DeviceContext::finish() {
    check(queue_.finish(), "clFinish");
}

void DeviceContext::run2d(cl::Kernel& k, const std::string& what, std::size_t gx, std::size_t gy,
                          std::size_t lx, std::size_t ly) {
    if (gx == 0 || gy == 0) return;
    gx = (gx + lx - 1) / lx * lx;
    gy = (gy + ly - 1) / ly * ly;
    check(queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(gx, gy), cl::NDRange(lx, ly)),
          "clEnqueueNDRangeKernel(" + what + ")");
}

DeviceContext& deviceContext(int index) {
    static std::mutex mutex;
    // Leaked on purpose (see the header).
    static auto* contexts = new std::map<int, std::unique_ptr<DeviceContext>>();
    const auto& list = devices();
    if (index < 0 || index >= int(list.size()))
        throw Error("OpenCL: no device with index " + std::to_string(index) + " (" +
                    std::to_string(list.size()) + " found)");
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = (*contexts)[index];
    if (!slot) slot = std::make_unique<DeviceContext>(list[std::size_t(index)]);
    return *slot;
}

}  // namespace fsw::opencl
