# Sourced by the attackers: `param NAME JOB` prints the string parameter NAME of the
# job document JOB (the test names its targets there, as a claim author could).
param() {
  sed -n "s/.*\"$1\": *\"\\([^\"]*\\)\".*/\\1/p" "$2" | head -n 1
}
