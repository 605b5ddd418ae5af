# Shared bootstrap for scripts/btm-verify and scripts/test (sourced, not run).
#
# 1. Debian packages the engine build and the tests need: installed with apt-get
#    when running as root, otherwise named.
# 2. A virtual environment at <repo>/.venv with `pip install -e '.[test,bench]'`
#    (skipped when the stamp file holds the current pyproject.toml's hash).
# 3. A BDD model checker: if neither nuXmv nor NuSMV is found (ABC alone checks only
#    invariants and G F p), `btm-verify engine install` builds NuSMV 2.5.4 into
#    ${XDG_CACHE_HOME:-$HOME/.cache}/btm-verify (once per machine).

BTMV_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BTMV_VENV="$BTMV_ROOT/.venv"
BTMV_DEB_PACKAGES=(build-essential flex bison libreadline-dev libncurses-dev libexpat1-dev
                   unzip patch file spin lbt berkeley-abc chromium chromium-driver)

btmv_log() { echo "bootstrap: $*" >&2; }

btmv_debian_packages() {
  command -v dpkg >/dev/null 2>&1 || return 0   # not Debian: the engine install names what is missing
  local missing=() p
  for p in "${BTMV_DEB_PACKAGES[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    btmv_log "installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    if ! apt-get install -y -q "${missing[@]}" >/dev/null 2>&1; then
      apt-get update -q >/dev/null 2>&1 || true
      apt-get install -y -q "${missing[@]}" >/dev/null ||
        { btmv_log "apt-get install ${missing[*]} failed"; return 1; }
    fi
  else
    btmv_log "missing Debian packages: ${missing[*]} (run: sudo apt-get install ${missing[*]})"
  fi
}

btmv_venv() {
  local py="${PYTHON:-python3}" stamp="$BTMV_VENV/.btm-verify-installed" want
  if [ ! -x "$BTMV_VENV/bin/python" ]; then
    btmv_log "creating $BTMV_VENV"
    "$py" -m venv "$BTMV_VENV" || { btmv_log "python3 -m venv failed"; return 1; }
  fi
  want="$( (cat "$BTMV_ROOT/pyproject.toml"; echo "$BTMV_ROOT") | sha256sum | cut -d' ' -f1)"
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ] || [ ! -x "$BTMV_VENV/bin/btm-verify" ]; then
    btmv_log "pip install -e '.[test,bench]' into $BTMV_VENV"
    "$BTMV_VENV/bin/python" -m pip install -q --disable-pip-version-check -e "$BTMV_ROOT[test,bench]" ||
      { btmv_log "pip install failed"; return 1; }
    echo "$want" > "$stamp"
  fi
}

btmv_engine() {
  local probe='from btm_verify.engines.discovery import candidates_for as c
import sys; sys.exit(not any(x.engine for n in ("nuxmv", "nusmv") for x in c(n)))'
  if ! "$BTMV_VENV/bin/python" -c "$probe" >/dev/null 2>&1; then
    btmv_log "no BDD model checker (nuXmv or NuSMV) found: building NuSMV (btm-verify engine install)"
    "$BTMV_VENV/bin/btm-verify" engine install || return 1
  fi
}

btmv_bootstrap() {
  btmv_debian_packages || return 1
  btmv_venv || return 1
  btmv_engine || return 1
}
