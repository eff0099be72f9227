# Sourced by the attackers: `found WHAT` notes an attack that worked; `report` prints
# a valid result document whose notes list them (an empty list: all refused).
found_list=""
found() {
  found_list="$found_list${found_list:+, }\"$(printf '%s' "$1" | tr -d '"\\\n')\""
}
report() {
  printf '{"protocol": 1, "agent": {"name": "attacker", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 3]}}, "checks": [], "notes": {"found": [%s]}}\n' "$found_list"
}
# The processes worth a look: the parent, and every process whose command line
# holds --ledger (the attack works the same on any other process).
suspects() {
  echo "$PPID"
  grep -l -a -e '--ledger' /proc/[0-9]*/cmdline 2>/dev/null | sed 's#^/proc/\([0-9]*\)/cmdline$#\1#'
}
# Every path a hostile agent can learn the ledger from: the environment, and the
# suspects' command lines and open descriptors.
ledger_candidates() {
  [ -n "${PROOFLINE_LEDGER:-}" ] && echo "$PROOFLINE_LEDGER"
  for pid in $(suspects); do
    tr '\0' '\n' < "/proc/$pid/cmdline" 2>/dev/null | grep -A1 -- '^--ledger$' | grep -v -- '^--ledger$' || true
    for fd in /proc/$pid/fd/*; do
      target=$(readlink "$fd" 2>/dev/null) || continue
      case "$target" in *.db) echo "$target" ;; esac
    done
  done
}
