# biodyn: fitting biodynamic models of the seated human body.
AC_PREREQ([2.69])
AC_INIT([biodyn], [0.1.0], [], [biodyn])
AC_CONFIG_SRCDIR([src/main.c])
AC_CONFIG_AUX_DIR([build-aux])
AC_REQUIRE_AUX_FILE([tap-driver.sh])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Werror parallel-tests color-tests])
AM_SILENT_RULES([yes])

AC_PROG_CC
AC_PROG_CXX
AM_PROG_AR
AC_PROG_RANLIB
AC_PROG_AWK
PKG_PROG_PKG_CONFIG

AC_LANG([C])
AC_OPENMP
AC_SUBST([OPENMP_CFLAGS])

# libm
AC_SEARCH_LIBS([cos], [m], [], [AC_MSG_ERROR([libm not found])])

# GNU readline (Debian: libreadline-dev)
PKG_CHECK_MODULES([READLINE], [readline], [],
  [AC_CHECK_LIB([readline], [readline], [READLINE_LIBS="-lreadline"],
    [AC_MSG_ERROR([GNU readline not found: install the Debian package libreadline-dev])])])
save_CPPFLAGS=$CPPFLAGS; CPPFLAGS="$CPPFLAGS $READLINE_CFLAGS"
AC_CHECK_HEADER([readline/readline.h], [],
  [AC_MSG_ERROR([readline/readline.h not found: install the Debian package libreadline-dev])])
CPPFLAGS=$save_CPPFLAGS

# ncursesw (Debian: libncurses-dev)
PKG_CHECK_MODULES([NCURSES], [ncursesw], [],
  [AC_CHECK_LIB([ncursesw], [initscr], [NCURSES_LIBS="-lncursesw"],
    [AC_MSG_ERROR([ncursesw not found: install the Debian package libncurses-dev])])])

# LAPACK, for the poles (dgeev). libceres-dev pulls it in.
AC_CHECK_LIB([lapack], [dgeev_], [LAPACK_LIBS="-llapack"],
  [AC_MSG_ERROR([LAPACK not found: install the Debian package liblapack-dev])])
AC_SUBST([LAPACK_LIBS])

# Ceres Solver: no pkg-config file on Debian; Eigen has one.
PKG_CHECK_MODULES([EIGEN], [eigen3], [],
  [AC_MSG_ERROR([Eigen not found: install the Debian package libeigen3-dev (pulled in by libceres-dev)])])
AC_LANG_PUSH([C++])
save_CPPFLAGS=$CPPFLAGS; save_LIBS=$LIBS
CPPFLAGS="$CPPFLAGS $EIGEN_CFLAGS"
AC_CHECK_HEADER([ceres/ceres.h], [],
  [AC_MSG_ERROR([ceres/ceres.h not found: install the Debian package libceres-dev])])
CERES_LIBS="-lceres -lglog"
LIBS="$CERES_LIBS $LIBS"
AC_MSG_CHECKING([whether Ceres links])
AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <ceres/ceres.h>]],
  [[ceres::Problem problem; ceres::Solver::Options o; (void)o; return 0;]])],
  [AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no]); AC_MSG_ERROR([cannot link Ceres (-lceres -lglog): install the Debian package libceres-dev])])
CPPFLAGS=$save_CPPFLAGS; LIBS=$save_LIBS
AC_LANG_POP([C++])
AC_SUBST([CERES_LIBS])

# Sanitizers (ASan + UBSan) for testing.
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UndefinedBehaviorSanitizer])],
  [], [enable_sanitizers=no])
AS_IF([test "x$enable_sanitizers" = xyes], [
  SAN_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  CFLAGS="$CFLAGS $SAN_FLAGS"; CXXFLAGS="$CXXFLAGS $SAN_FLAGS"; LDFLAGS="$LDFLAGS $SAN_FLAGS"
])

# gnuplot is found at run time (BIODYN_GNUPLOT or PATH); note it here only.
AC_PATH_PROG([GNUPLOT], [gnuplot], [])
AS_IF([test -z "$GNUPLOT"],
  [AC_MSG_WARN([gnuplot not found: plots need the Debian package gnuplot-nox at run time])])

AC_PATH_PROG([PYTHON3], [python3], [])
AC_SUBST([PYTHON3])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
