# The slow integration tests' COST (ctest's estimate of a test's seconds), read by ctest after
# the discovered tests (TEST_INCLUDE_FILES, tests/CMakeLists.txt). `ctest -j2` starts tests in
# descending cost, so the longest start first and the short ones fill in beside them at the end;
# without this a clean tree (no Testing/Temporary/CTestCostData.txt yet) runs them in name order
# and a long test started last is the suite's tail. Once ctest has timed a test, its measured
# time is used instead. Seconds at -j2 on a 2-core machine, from CI's last run and issue 30's
# changes; only their order matters. A test not named here costs 0; a name that matches no
# test is ignored.
set(_bioforage_costs
    integration_campaign_test.IntegrationCampaign.SmokeCampaignKilledResumedAndReported 71
    integration_soak_test.IntegrationSoakTest.AMinuteOfChaosLosesNothing 65
    integration_compose_test.IntegrationCompose.DemoRunsKillsAndRejoinsAgent2 64
    integration_faults_test.IntegrationFaultsTest.APausedAgentIsDroppedAndRejoinsWhenContinued 58
    integration_learning_test.IntegrationLearningTest.FourRobotsShareOutTheFourTargets 48
    integration_fault_tolerance_test.FaultToleranceTest.WithHungerTheColonyCompletesItsCyclesAfterLosingItsRedSpecialist 36
    integration_slurm_test.IntegrationSlurm.SmokeCampaignInTwoShardsMergedAndResumed 33
    integration_spec_fuzz_test.IntegrationSpecFuzzTest.MutatedSpecsExitZeroOrTwo 29
    integration_demo_test.DemoTest.UntilStableEndsStableBeforeTheCapWithTheSolutionAndItsEmergence 25
    integration_netns_test.IntegrationNetnsTest.ASplitRunGivesTheLoopbackEventsAndAgentsRejoinAfterAnOutage 23
    integration_executor_test.IntegrationExecutorTest.ARunEndedStableIsTheSameInOneProcess 23
    integration_report_test.IntegrationReport.SummaryAndReportGiveTheSameDiversityAndRiseTime 22
    integration_install_test.InstallTest.InstalledTreeRunsCampaignsAndReportsWithTheCheckoutHidden 20
    integration_fault_tolerance_test.FaultToleranceTest.WithoutItTheStallDetectorEndsTheRunNamingTheOrphanedColour 18
    integration_run_test.IntegrationRunTest.RestartedAgentRejoins 18
    integration_run_test.IntegrationRunTest.BadCommandSamplesAreDroppedCountedAndLogged 15
    integration_mcap_test.IntegrationMcapTest.TheRunsMcapReadsWholeWithTheRunsCounts 15
    integration_executor_test.IntegrationExecutorTest.TheDefaultExperimentIsTheSameInOneProcess 15
    integration_executor_test.IntegrationExecutorTest.AnLtmRunIsTheSameInOneProcess 15
    integration_secure_test.IntegrationSecureTest.StrangersAndOtherAgentsCanNeitherReadNorMoveARobot 14
    integration_faults_test.IntegrationFaultsTest.APausedWorldIsLostThenRejoinsWithoutDroppingItsAgents 14
    integration_report_html_test.ReportHtmlTest.HeadlessChromiumRendersTheRunPage 13
    integration_launcher_test.IntegrationLauncherTest.NoRestartEndsTheRunAtTheFirstCrashAsBefore 13
    integration_launcher_test.IntegrationLauncherTest.AWorldAndASupervisorKilledFromOutsideAreStartedAgain 12
    integration_run_test.IntegrationRunTest.SameSeedGivesIdenticalEvents 12
    integration_faults_test.IntegrationFaultsTest.APausedSupervisorIsLostThenRejoinsCountingNoCycleTwice 12
    integration_launcher_test.IntegrationLauncherTest.AKilledLaunchersRunGoesOnWithResume 11
    integration_executor_test.IntegrationExecutorTest.ThreeRobotsInAnotherArenaAreTheSameInOneProcess 10
    integration_controllers_test.IntegrationControllers.ACampaignComparesTwoControllersSideBySide 10)
list(LENGTH _bioforage_costs _n)
math(EXPR _last "${_n} - 1")
foreach(_i RANGE 0 ${_last} 2)
  math(EXPR _j "${_i} + 1")
  list(GET _bioforage_costs ${_i} _test)
  list(GET _bioforage_costs ${_j} _cost)
  set_tests_properties(${_test} PROPERTIES COST ${_cost})
endforeach()
