# Sourced by the scripts: `timed NAME COMMAND...` runs COMMAND, returns its status and, where
# MILLFIRE_STAGE_TIMES names a file, appends "SECONDS NAME" to it (.ci/run's last table).
timed() {
  local name=$1 start=$SECONDS status=0
  shift
  "$@" || status=$?
  if [[ -n ${MILLFIRE_STAGE_TIMES:-} ]]; then
    printf '%6d s  %s\n' $((SECONDS - start)) "$name" >> "$MILLFIRE_STAGE_TIMES"
  fi
  return $status
}
