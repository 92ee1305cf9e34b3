<?xml version="1.0"?>
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Service>
        <Name>Timer</Name>
        <FriendlyName>Timer</FriendlyName>
        <Contract>http://schemas.microsoft.com/robotics/2006/08/timer.html</Contract>
        <Instances><ServiceInstance><Name>Timer</Name></ServiceInstance></Instances>
      </Service>
      <Service>
        <Name>SimpleDialog</Name>
        <Contract>http://schemas.microsoft.com/robotics/2006/08/dialog.html</Contract>
      </Service>
      <Service>
        <Name>Speech</Name>
        <FriendlyName>Speech Recognizer</FriendlyName>
        <Contract>http://schemas.microsoft.com/robotics/2008/02/speechrecognizer.html</Contract>
      </Service>
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Merge><Name>merge</Name><Sinks><Sink><Name>first</Name></Sink><Sink><Name>again</Name></Sink></Sinks></Merge>
              <NoOp><Name>tick</Name></NoOp>
              <Invoke>
                <Name>wait</Name>
                <Peer>program.Timer.Timer</Peer>
                <Hint><DssType><Name>Microsoft.Robotics.Services.Timer.Wait</Name><Contract>http://schemas.microsoft.com/robotics/2006/08/timer.html</Contract></DssType></Hint>
                <ResponseTypeChoice><Name>iftype</Name><Sources><ResponseSource><Name>out</Name></ResponseSource></Sources></ResponseTypeChoice>
              </Invoke>
              <Invoke>
                <Name>alert</Name>
                <Peer>program.SimpleDialog.SimpleDialog</Peer>
                <Hint><DssType><Name>Microsoft.Robotics.Services.Sample.Dialog.Alert</Name></DssType></Hint>
              </Invoke>
              <Invoke>
                <Name>listen</Name>
                <Peer>program.Speech.Speech</Peer>
                <Hint><DssType><Name>Speech.Proxy.Recognize</Name></DssType></Hint>
              </Invoke>
            </Nodes>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.merge.first</To></Connection>
              <Connection><From>program.activity.Start.merge.source</From><To>program.activity.Start.tick.sink</To></Connection>
              <Connection><From>program.activity.Start.tick.source</From><To>program.activity.Start.wait.in</To></Connection>
              <Connection><From>program.activity.Start.wait.iftype.out</From><To>program.activity.Start.merge.again</To></Connection>
              <Connection><From>program.activity.Start.tick.source</From><To>program.activity.Start.alert.in</To></Connection>
              <Connection><From>program.activity.Start.tick.source</From><To>program.activity.Start.listen.in</To></Connection>
              <Connection><From>program.activity.Start.tick.source</From><To>program.activity.Start.nowhere.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
</ViewModel>
