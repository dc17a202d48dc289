# SPELL language as documented (see README.md beside this file for the sources)
functions:  # Appendix A, table of functions
  [Abort, BuildTC, CreateDictionary, ChangeLanguageConfig, DisableAlarm, DisableUserAction, DismissUserAction,
   Display, EnableAlarm, EnableUserAction, Event, Finish, GetResource, GetTM, GetLimits, IsAlarmed,
   LoadDictionary, OpenDisplay, Pause, PrintDisplay, Prompt, SaveDictionary, Send, SetGroundParameter,
   SetUserAction, SetResource, SetLimits, StartProc, Verify, WaitFor, Step, Goto]
# Step and Goto are documented in §4.14.1-4.14.2 (flow control), outside the appendix table
modifiers:  # Appendix B, table of modifiers; ConfirmCritical §4.5.6, ReleaseTime §4.5.3, Group §4.5.10, Verbosity §3.6
  [AdjLimits, Automatic, Block, Blocking, Confirm, Default, Delay, HandleError, HiBoth, HiRed, HiYel, Host,
   IgnoreCase, Interval, LoadOnly, LoBoth, LoRed, LoYel, Message, Midpoint, Notify, OnFailure, OnTrue, OnFalse,
   Printer, PromptUser, Radix, Retries, SendDelay, Severity, Time, Timeout, Tolerance, Type, Units, Until,
   ValueFormat, ValueType, Visible, Wait, ConfirmCritical, ReleaseTime, Group, Verbosity]
keyword_arguments: [command, args, verify, group, sequence, config, addInfo]
constants:
  operators: [eq, ge, gt, lt, le, neq, bw, nbw]
  actions: [ABORT, SKIP, REPEAT, RESEND, RECHECK, CANCEL, NOACTION]
  severities: [INFORMATION, WARNING, ERROR]
  prompt_types: [OK, CANCEL, OK_CANCEL, YES, NO, YES_NO, ALPHA, NUM, DATE, LIST]
  time: [SECOND, MINUTE, HOUR, NOW]
  value_formats: [ENG, RAW]
