#!/usr/bin/env bash
# Installs whatever is missing on a fresh machine, then returns quickly on later runs:
#   npm packages (npm ci when the lockfile changed), the wasm32 Rust target, the wasm build
#   (when wasm-dsp sources changed), and with --test the test tools from Debian
#   (chromium, espeak-ng, sox, binaryen's wasm-opt, nats-server, Asterisk voice prompts,
#   KLettres' recorded letters and syllables, Festival with one Italian diphone voice), and with
#   --train Festival and the diphone voices the voice trainer learns from
#   (tools/lipsync/diphone-corpus.js DIPHONE_VOICES).
set -euo pipefail
cd "$(dirname "$0")/.."
want_test=0
want_train=0
for a in "$@"; do
  case "$a" in
    --test) want_test=1 ;;
    --train) want_train=1 ;;
    *) echo "[setup] unknown option $a (expected --test or --train)" >&2; exit 2 ;;
  esac
done

say() { echo "[setup] $*"; }

# 1. npm packages. npm ci when node_modules is missing or older than the lockfile.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages (npm ci)…"
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules/.package-lock.json
fi

# 2. Debian packages for tests, training and the wasm optimiser.
missing=()
if [ "$want_test" = 1 ] || [ "$want_train" = 1 ]; then
  command -v festival >/dev/null || missing+=(festival)
  command -v sox >/dev/null || missing+=(sox)
  [ -d /usr/share/festival/voices/italian/lp_diphone ] || missing+=(festvox-italp16k)
fi
if [ "$want_train" = 1 ]; then
  # Real speakers' diphones for training (tools/lipsync/diphone-corpus.js DIPHONE_VOICES).
  for v in italian/pc_diphone:festvox-itapc16k finnish/suo_fi_lj_diphone:festvox-suopuhe-lj \
           finnish/hy_fi_mv_diphone:festvox-suopuhe-mv czech/czech_dita:festvox-czech-dita \
           czech/czech_krb:festvox-czech-krb czech/czech_machac:festvox-czech-machac czech/czech_ph:festvox-czech-ph; do
    [ -d "/usr/share/festival/voices/${v%%:*}" ] || missing+=("${v#*:}")
  done
fi
if [ "$want_test" = 1 ]; then
  [ -x /usr/bin/chromium ] || missing+=(chromium)
  command -v espeak-ng >/dev/null || missing+=(espeak-ng)
  command -v wasm-opt >/dev/null || missing+=(binaryen)
  command -v nats-server >/dev/null || missing+=(nats-server)
  # Real test voices for the voice evaluation (bench/voice/corpora.js REAL_VOICES).
  for v in es-wav:es_MX_f_Allison it-wav:it_IT_m_Carlo fr-wav:fr_CA_f_June; do
    [ -d "/usr/share/asterisk/sounds/${v#*:}/letters" ] || missing+=("asterisk-core-sounds-${v%%:*}")
  done
  [ -d /usr/share/asterisk/sounds/it_IT_f_Menardi/letters ] || missing+=(asterisk-prompt-it-menardi-wav)
  # KLettres letters and syllables of native speakers (bench/voice/corpora.js KLETTRES_VOICES).
  [ -f /usr/share/klettres/es/sounds.xml ] || missing+=(klettres-data)
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${missing[*]} (apt-get)…"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# 3. Rust's wasm32 target.
if ! command -v cargo >/dev/null; then
  echo "[setup] cargo is missing: install Rust (rustup) first" >&2
  exit 1
fi
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown Rust target…"
  rustup target add wasm32-unknown-unknown
fi

# 4. The wasm build (skipped when sources are unchanged).
bash scripts/build-wasm.sh
