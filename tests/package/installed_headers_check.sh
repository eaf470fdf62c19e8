# Sourced by the package tests: check_installed_headers <source dir> <installed include dir>
# fails unless the installed headers are exactly the public headers of include/sonarslam (no
# internal header of src/, no test header) and nothing else of the source tree's tests is there.
check_installed_headers() {
  local source="$1" installed="$2"
  local expected actual
  expected=$(cd "$source/include" && find sonarslam -name '*.h' | sort)
  actual=$(cd "$installed" && find . -type f | sed 's|^\./||' | sort)
  if [[ "$expected" != "$actual" ]]; then
    echo "installed headers differ from include/sonarslam:"
    diff <(echo "$expected") <(echo "$actual")
    return 1
  fi
  # No internal header (src/<stage>/*.h) and no test header under any name.
  local internal
  for internal in $(cd "$source" && find src tests -name '*.h' -printf '%f\n' | sort -u); do
    if find "$installed" -name "$internal" | grep -q .; then
      # A public header may share a file name with an internal one of another folder only if
      # it is in include/ too (then it is in $expected above).
      if ! (cd "$source/include" && find . -name "$internal" | grep -q .); then
        echo "internal or test header $internal is installed"
        return 1
      fi
    fi
  done
}
