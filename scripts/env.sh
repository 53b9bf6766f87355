# Sourced by the scripts: puts the project's venv first and points `ort` at the ONNX Runtime
# library of the onnxruntime wheel (load-dynamic; nothing is downloaded at build or run time).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$root/.venv/bin:$PATH"
if [[ -z "${ORT_DYLIB_PATH:-}" ]]; then
  ORT_DYLIB_PATH="$(ls "$root"/.venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.* 2>/dev/null | head -n1 || true)"
  export ORT_DYLIB_PATH
fi
